// The <snake-lab> element's clock: requestAnimationFrame asks the worker for as many steps as the
// chosen speed has earned (Train, Pause, Step, the speed menu and `speed` attribute), counts the
// steps per second shown beside the controls and keeps the frame intervals for the e2e tests.
// Mixed into SnakeLab's prototype by snake-lab.js (`this` is the element).

// The clock's speeds when a view's `static clock` names none.
const SPEEDS = [
  ['1 step/s', 1], ['3 steps/s', 3], ['10 steps/s', 10], ['30 steps/s', 30], ['100 steps/s', 100],
  ['300 steps/s', 300], ['1k steps/s', 1000], ['10k steps/s', 10000], ['as fast as it goes', Infinity],
];

export const clockMethods = {
  speeds() {
    return this.clock.speeds ?? SPEEDS;
  },

  // The speed as a `speed` attribute would give it.
  speedAttribute() {
    const value = this.speeds()[this.speedIndex]?.[1];
    if (value === undefined) return undefined;
    return value === Infinity ? 'max' : String(value / (this.clock.speedScale ?? 1));
  },

  // Sets the clock from a `speed` attribute. One that is neither a positive number nor `max`
  // leaves the clock as it was (at its default, the first time) and returns the error to show.
  setSpeed(value) {
    const { speedScale = 1, defaultSpeed = 300 } = this.clock;
    let speed = value === 'max' ? Infinity : Number(value || defaultSpeed);
    let error = null;
    if (!(speed > 0)) {
      error = `speed must be a positive number of steps per second or "max", got '${value}'`;
      if (this.speedIndex !== undefined) return error;
      speed = defaultSpeed;
    }
    const wanted = speed * speedScale;
    const speeds = this.speeds();
    const index = speeds.findIndex(([, v]) => v >= wanted);
    this.speedIndex = index < 0 ? speeds.length - 1 : index;
    const select = this.shadow.querySelector('[data-act=speed]');
    if (select) select.value = String(this.speedIndex);
    return error;
  },

  play() {
    if (this.idle) {
      this.start().then((built) => built && this.play());
      return;
    }
    if (this.running || !this.worker) return;
    this.running = true;
    this.lastTick = performance.now();
    this.credit = 0;
    const tick = (now) => {
      if (!this.running) return;
      // rAF's timestamp is the frame's start, which can precede the performance.now() read in
      // play(): clamp, or the first interval is negative (and Infinity × negative poisons credit).
      const elapsed = Math.max(0, now - this.lastTick);
      this.lastTick = now;
      this.frameTimes.push(elapsed);
      if (this.frameTimes.length > 600) this.frameTimes.shift();
      const speed = this.speeds()[this.speedIndex][1];
      if (speed === Infinity) {
        if (!this.inFlight) this.advance(Infinity);
      } else {
        // At most a quarter second of backlog, so a slow frame does not cause a burst.
        this.credit = Math.min(this.credit + (speed * elapsed) / 1000, Math.max(1, speed / 4));
        if (!this.inFlight && this.credit >= 1) {
          const steps = Math.floor(this.credit);
          this.credit -= steps;
          this.advance(steps);
        }
      }
      this.raf = requestAnimationFrame(tick);
    };
    this.raf = requestAnimationFrame(tick);
    this.toggleAttribute('running', true);
    this.view.onRunning?.(true);
  },

  // One step of the view's size (a 2.5 s decision for the light snake), paused: the Step button.
  step() {
    this.pause();
    return this.advance(this.clock.stepSize ?? 1);
  },

  pause() {
    const wasRunning = this.running;
    this.running = false;
    cancelAnimationFrame(this.raf);
    this.toggleAttribute('running', false);
    if (wasRunning) this.view?.onRunning?.(false);
  },

  async advance(steps) {
    if (this.inFlight) return;
    this.inFlight = true;
    try {
      const { frame } = await this.request({ type: 'advance', steps, greedy: this.greedy, sliceMs: 20 });
      this.stepsDone += frame.stepsDone;
      this.countRate(frame.stepsDone);
    } catch (err) {
      this.pause();
      this.showError(err.message);
    } finally {
      this.inFlight = false;
    }
    // As fast as it goes: ask again at once rather than at the next animation frame, so the
    // worker is never idle waiting for the page (frames are still drawn as they arrive).
    if (this.running && steps === Infinity && this.speeds()[this.speedIndex][1] === Infinity) this.advance(Infinity);
  },

  // Steps per second of wall clock over the last second or so, as the user experiences it.
  countRate(steps) {
    const now = performance.now();
    this.rateWindow = this.rateWindow.filter(([t]) => now - t < 1000);
    this.rateWindow.push([now, steps]);
    const span = Math.max(now - this.rateWindow[0][0], 250);
    const total = this.rateWindow.reduce((sum, [, n]) => sum + n, 0);
    this.stepsPerSecond = (total / span) * 1000;
    this.rateEl.textContent = this.clock.rate?.(this.stepsPerSecond) ?? `${Math.round(this.stepsPerSecond).toLocaleString()} steps/s`;
  },

  // Frame intervals seen by requestAnimationFrame while training, for the end-to-end test.
  frameStats() {
    const t = this.frameTimes.slice(5).sort((a, b) => a - b);
    if (t.length === 0) return null;
    const at = (q) => t[Math.min(t.length - 1, Math.floor(q * t.length))];
    return { frames: t.length, median: at(0.5), p95: at(0.95), max: t[t.length - 1] };
  },
};
