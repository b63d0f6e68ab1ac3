// Shared by the link page test (not a test file itself, never shipped): a stand-in for Web
// Serial's navigator.serial, for a page opened by Playwright (page.addInitScript(installSerialStandIn,
// url)). Its one port is a WebSocket to `url` (serial-bridge.mjs, which relays to the simulated
// robot), with the SerialPort shape the page uses: open(options), readable, writable, close().
// The options the page opened it with are kept in window.serialStandIn.openedWith.
// Self-contained: Playwright sends the function's source to the page.
export function installSerialStandIn(url) {
  const state = { openedWith: null, requests: 0 };
  window.serialStandIn = state;
  class StandInPort {
    async open(options) {
      if (this.socket) throw new DOMException('The port is already open.', 'InvalidStateError');
      state.openedWith = options;
      const socket = new WebSocket(url);
      socket.binaryType = 'arraybuffer';
      await new Promise((resolve, reject) => {
        socket.onopen = resolve;
        socket.onerror = () => reject(new DOMException('Failed to open serial port.', 'NetworkError'));
      });
      this.socket = socket;
      this.readable = new ReadableStream({
        start(controller) {
          socket.onmessage = (e) => controller.enqueue(new Uint8Array(e.data));
          socket.onclose = () => { try { controller.close(); } catch { /* cancelled already */ } };
        },
        cancel() { socket.onmessage = null; },
      });
      this.writable = new WritableStream({ write(chunk) { socket.send(chunk); } });
    }

    async close() {
      this.socket?.close();
      this.socket = null;
      this.readable = null;
      this.writable = null;
    }

    getInfo() { return { usbVendorId: 0x2341, usbProductId: 0x0042 }; } // an Arduino Mega 2560's
  }
  const port = new StandInPort();
  const serial = {
    requestPort: async () => { state.requests++; return port; },
    getPorts: async () => [port],
    addEventListener() {},
    removeEventListener() {},
  };
  Object.defineProperty(Navigator.prototype, 'serial', { configurable: true, get: () => serial });
}
