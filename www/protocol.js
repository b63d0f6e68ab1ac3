// The contracts between the page's three parts, written down once: the messages between a
// <snake-lab> element (snake-lab.js) and its worker (worker.js), the Task each task's worker
// module makes (tasks/lab-task.js for every lab Rust runs for the page, and
// tasks/codesign/coordinator.js for co-design's pool of workers) and the View each task's page
// module exports (tasks/<task>/view.js). Types only: importing this module does nothing at run
// time.
//
// Who owns what: the worker owns the lab (the wasm object) and answers with plain data; the
// element owns the clock (requestAnimationFrame), the host controls and the error line; the view
// owns its part of the page and only draws what arrives.

// ---- Messages, element → worker -------------------------------------------------------------

/**
 * Builds the task's lab from `config` (the view's `configFromAttributes()` or `config()`). A bad
 * config is answered with an `error` and the old lab is kept. Answered with `ready`.
 * @typedef {object} InitMessage
 * @property {'init'} type
 * @property {number} id request id, echoed in the reply
 * @property {string} task a name in tasks/registry.js
 * @property {object} config the task's own config object, passed to its `create`
 * @property {number} [run] which of the labs this worker holds (an experiment's run,
 *   runs/run-set.js); default 0. Every request may carry it.
 */

/**
 * Runs up to `steps` steps (Infinity = as many as fit in `sliceMs`). Answered with `frame`.
 * @typedef {object} AdvanceMessage
 * @property {'advance'} type
 * @property {number} id
 * @property {number} steps
 * @property {boolean} greedy watch the greedy policy instead of learning
 * @property {number} sliceMs wall-clock time slice of this request
 */

/**
 * Runs one of the task's named commands (see each task's `command`). Answered with `result`.
 * @typedef {object} CommandMessage
 * @property {'command'} type
 * @property {number} id
 * @property {string} name
 * @property {object} args
 */

/**
 * For tests only (the page never sends it): the worker traps for real (a wasm `unreachable`
 * in a one-function module it compiles for the purpose: the same `WebAssembly.RuntimeError` a
 * trap of the lab's instance throws), so the end-to-end tests take the path a Rust bug would. Answered with a fatal `error` (unless `uncaught`).
 * @typedef {object} TrapMessage
 * @property {'trap'} type
 * @property {number} id
 * @property {boolean} [uncaught] trap from a timer instead, outside any request: the browser
 *   reports it as the worker's `error` event, not a reply
 */

/** @typedef {InitMessage | AdvanceMessage | CommandMessage | TrapMessage} Request */

// ---- Messages, worker → element -------------------------------------------------------------

/**
 * @typedef {object} ReadyMessage
 * @property {'ready'} type
 * @property {number} id
 * @property {object} info the new task's `info()`
 * @property {Frame} frame its first frame
 */

/**
 * @typedef {object} FrameMessage
 * @property {'frame'} type
 * @property {number} id
 * @property {Frame} frame
 */

/**
 * @typedef {object} ResultMessage
 * @property {'result'} type
 * @property {number} id
 * @property {*} result what the command returned (plain data)
 * @property {object} info the task's `info()` after the command
 * @property {Frame} frame the task's frame after the command
 */

/**
 * Any failure of a request; `message` is the Rust `Error`'s text for bad input.
 * @typedef {object} ErrorMessage
 * @property {'error'} type
 * @property {number} id the failed request's id
 * @property {string} message
 * @property {boolean} [fatal] set when wasm trapped (a `WebAssembly.RuntimeError`, e.g. a Rust
 *   panic's `unreachable`): the instance is unusable, so the element stops the worker and offers
 *   Restart
 * @property {string | null} kind the thrown error's `kind` (`SnakelabErrorKind` in the package's
 *   `.d.ts`: `"config"`, `"policy-file"`, ...), null for an error that is not the package's
 * @property {string | null} field its `field`: the config field's path or the argument's name
 */

/** @typedef {ReadyMessage | FrameMessage | ResultMessage | ErrorMessage} Reply */

/**
 * What the view draws: a plain object of the task's choosing. Its typed-array values are
 * transferred, not copied. A frame answering `advance` also carries `stepsDone` (steps run) and
 * may carry `elapsedMs`; the element's steps/s display counts `stepsDone`. `events` are what
 * happened since the last frame (finished episodes, a goal reached, ...), in order: the element
 * dispatches each as a CustomEvent after the view has drawn the frame (names and details in
 * events.js; the element adds `task` to every detail).
 * @typedef {object & {stepsDone?: number, elapsedMs?: number, events?: import('./events.js').LabEvent[]}} Frame
 */

// ---- The worker side of a task (tasks/lab-task.js, codesign/coordinator.js) ---------------

/**
 * A task's worker module exports `create(wasm, config, task)`, returning a Task or a promise of
 * one; it throws (with Rust's message) on a bad config. A lab Rust runs for the page (the
 * wasm `TaskLab`: the maze, the light snake, the crawler, the Snake game) needs no module of its own: tasks/lab-task.js is
 * its worker module, one adapter for all of them, which builds `new TaskLab(task, config)` and
 * takes the clock's chunk, the frames with their events, the commands (and which of them change
 * saved state, and which run in pieces within a time slice) and when a snapshot can be taken
 * from it. Co-design keeps its own module (`codesign/coordinator.js`): it runs a pool of
 * workers, one lab each.
 * @callback CreateTask
 * @param {object} wasm the wasm package's exports (the lab classes, `version()`)
 * @param {object} config
 * @param {string} task the task's name in tasks/registry.js
 * @returns {Task | Promise<Task>}
 */

/**
 * @typedef {object} Task
 * @property {() => object} info what does not change between frames: the effective config (so
 *   the view fills its form from it), the lab's `layout()` (so the view reads named fields),
 *   labels, shapes, `version`
 * @property {() => Frame} frame the state to draw now
 * @property {(request: AdvanceMessage) => Frame | Promise<Frame>} advance runs steps within the
 *   request's budget (tasks/time-slice.js) and returns the frame after them
 * @property {(name: string, args: object) => *} command a named command; throws on an unknown one.
 *   Every task has `historyCsv`, answering `[{file, csv}]`: each history it keeps (episodes,
 *   trials, evaluations) as CSV (tasks/csv.js), for the element's Download CSV button. Every
 *   task that saves its lab (tasks/autosave.js) has `forgetSaved` and `savedStatus`, answering
 *   the frame's `saved` status once the save being written (if any) has landed
 * @property {() => void} [dispose] frees what the task owns beyond its wasm objects (workers)
 */

// ---- The page side of a task (tasks/<task>/view.js) -----------------------------------------

/**
 * The host controls a view may use, by their `data-act` name. The element hides those a view
 * does not list in `static controls`.
 * @typedef {'train' | 'pause' | 'step' | 'reset' | 'greedy' | 'speed'} HostControl
 */

/**
 * How a view paces its task in its own unit (every field optional).
 * @typedef {object} Clock
 * @property {Array<[string, number]>} [speeds] [label, steps per second] (Infinity = as fast as it
 *   goes)
 * @property {number} [speedScale] steps per unit of the `speed` attribute (default 1)
 * @property {number} [defaultSpeed] the `speed` attribute's value when absent (default 300)
 * @property {number} [stepSize] steps per Step click (default 1)
 * @property {(stepsPerSecond: number) => string} [rate] the text shown next to the speed
 */

/**
 * What the element hands its view.
 * @typedef {object} LabHost
 * @property {(name: string, args?: object, options?: {keepError?: boolean}) => Promise<*>} command
 *   runs a task command; shows (and rethrows) its error; `keepError` leaves a shown error up
 * @property {() => Promise<void>} reset rebuilds the lab from the view's `config()`
 * @property {() => void} play starts the clock
 * @property {() => void} pause stops it
 * @property {(message: string) => void} error shows a message on the error line
 * @property {(text: string) => void} status sets the header's status text
 * @property {(text: string) => void} announce says a sentence through the element's live region
 *   (a11y.js's Announcer: at most one every few seconds), without showing it in the status line
 */

/**
 * A task's view module exports `View`, a class with these statics and methods:
 * - `static title` (string): the lab's heading, naming the paper the task follows;
 * - `static attributes` (string[], optional): the embed attributes `configFromAttributes` reads;
 *   the element rebuilds the lab when one changes and warns about any other;
 * - `static clock` ({@link Clock}, optional);
 * - `static controls` ({@link HostControl}[], optional, default all): the host controls it uses;
 * - `constructor(root, host)`: builds its part of the page under `root`, a {@link LabHost};
 * - `configFromAttributes(element, {opening})`: a config from the element's attributes; `opening`
 *   (the page's first build) asks a view that saves its lab to continue the saved one (`restore`);
 * - `config()`: the config from the view's form (Reset, Apply);
 * - `beforeReset()` (optional): clears what a new lab makes stale;
 * - `onInfo(info)`: a task's `info()` (on ready and after every command);
 * - `onFrame(frame)`: a {@link Frame} to draw;
 * - `onRunning(running)` (optional): the clock started or stopped, for a task that works on its
 *   own between frames;
 * - `sharedConfig(config)` (optional): the config a shared link carries, given the one the lab
 *   was built from, with what changed since (the maze's edited walls);
 * - `describe(canvas)` (optional): what one of its canvases shows now (what the robot is doing),
 *   for the canvas's text alternative (a11y.js); '' to fall back to the canvas's figure caption
 *   or the status line;
 * - `redraw()` (optional): draws its canvases again after a colour-scheme change (theme.js), for
 *   a paused lab; a view without it is redrawn in the new palette by its next frame;
 * - `runCurves()` and `records(frame, info)` (optional, together): what an experiment of several
 *   runs (runs/panel.js) draws as bands. `runCurves()` gives `{lab, x, charts}`: the Rust lab's
 *   name (`maze`, `deep`, `light-snake`, `snake-game`), the record number's field (`episode`,
 *   `trial`) and each learning chart as `{chart, metric}` (its LiveChart and the field of the
 *   lab's records it plots); `records(frame, info)` gives the records a frame of any run brings,
 *   as objects keyed by the Rust lab's record fields and `x`. A view without them has no runs
 *   control.
 *
 * The element reads the first config from the page's hash (a shared link, share.js), else from
 * its `config` attribute (embed code, JSON), and only else calls `configFromAttributes`.
 * @typedef {object} ViewClass
 */

/**
 * One line of tasks/registry.js: how to load a task's two modules.
 * @typedef {object} TaskModules
 * @property {() => Promise<{create: CreateTask}>} worker loads the worker side (in the worker)
 * @property {() => Promise<{View: ViewClass}>} view loads the page side (in the page)
 */

export {};
