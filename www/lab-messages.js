// The <snake-lab> element's side of the page/worker protocol (protocol.js): requests with their
// ids, the replies that settle them, and the frames' events dispatched on the element.
// Mixed into SnakeLab's prototype by snake-lab.js (`this` is the element).
import { dispatch } from './events.js';

// A worker's error reply as the Error a request rejects with, its `kind` and `field` kept.
const failure = (data) => Object.assign(new Error(data.message), { kind: data.kind ?? null, field: data.field ?? null });

export const messageMethods = {
  // Every request but `init` waits for the lab being built (at load, Restart or Reset), so a
  // Train pressed meanwhile runs on the new lab instead of reaching a worker without one.
  request(message) {
    if (this.idle) {
      const started = message.type === 'command' ? this.started : this.start();
      return started.then(() => this.request(message));
    }
    if (message.type !== 'init' && this.building) return this.building.then(() => this.request(message));
    return this.send(message);
  },

  send(message) {
    if (!this.worker) return Promise.reject(new Error(`the lab's worker stopped: ${this.stopped}`));
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject });
      this.worker.postMessage({ ...message, id });
    });
  },

  onMessage(data) {
    const waiter = this.pending.get(data.id);
    this.pending.delete(data.id);
    if (data.type === 'error' && data.fatal) {
      waiter?.reject(failure(data));
      this.workerStopped(data.message);
      return;
    }
    if (data.type === 'error') {
      if (waiter) waiter.reject(failure(data));
      else this.showError(data.message, data);
      return;
    }
    if (data.info) {
      this.effectiveConfig = data.info.config;
      this.view.onInfo(data.info);
    }
    if (data.type === 'ready') dispatch(this, 'ready', { task: this.task, config: data.info?.config, restored: Boolean(data.info?.restored) });
    if (data.frame) {
      this.view.onFrame(data.frame);
      this.describeCanvases();
    }
    for (const { type, detail } of data.frame?.events ?? []) dispatch(this, type, { task: this.task, ...detail });
    waiter?.resolve(data);
  },

  // `keepError`: a periodic command (a view's own clock) whose success says nothing about the
  // message shown, so it must not hide it.
  async command(name, args, { keepError = false } = {}) {
    try {
      const reply = await this.request({ type: 'command', name, args });
      if (!keepError) this.clearError();
      return reply.result;
    } catch (err) {
      this.showError(err.message, err);
      throw err;
    }
  },
};
