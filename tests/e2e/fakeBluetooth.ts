// A Web Bluetooth stand-in for the data path, injected with page.addInitScript: one Nordic UART
// peripheral whose TX characteristic notifies recorded protocol bytes in 20-byte notifications,
// paced like a radio. CDP's BluetoothEmulation covers the chooser and GATT (bluetooth.spec.ts) but
// cannot push notifications; everything above this stand-in is the page's own code. The function
// is serialised into the page: it must not use anything from outside.

export interface FakeBluetoothConfig {
  bytes_b64: string;
  /** Payload of one notification (20 on a default ATT MTU). */
  notifyBytes: number;
  /** Line pace, bytes per ms. */
  bytesPerMs: number;
}

export interface FakeBluetoothState {
  calls: string[];
  notifications: number;
  delivered: number;
}

export function installFakeBluetooth(cfg: FakeBluetoothConfig): void {
  const NUS = '6e400001-b5a3-f393-e0a9-e50e24dcca9e';
  const TX = '6e400003-b5a3-f393-e0a9-e50e24dcca9e';
  const bin = atob(cfg.bytes_b64);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
  const state: FakeBluetoothState = { calls: [], notifications: 0, delivered: 0 };
  let timer = 0;

  const tx = Object.assign(new EventTarget(), {
    value: null as DataView | null,
    async startNotifications() {
      state.calls.push('startNotifications');
      const start = performance.now();
      timer = window.setInterval(() => {
        const due = Math.min(bytes.length, Math.floor((performance.now() - start) * cfg.bytesPerMs));
        while (state.delivered < due) {
          const end = Math.min(state.delivered + cfg.notifyBytes, bytes.length);
          tx.value = new DataView(bytes.slice(state.delivered, end).buffer);
          state.delivered = end;
          state.notifications++;
          tx.dispatchEvent(new Event('characteristicvaluechanged'));
        }
      }, 10);
      return tx;
    },
    async stopNotifications() {
      state.calls.push('stopNotifications');
      window.clearInterval(timer);
      return tx;
    },
  });
  const server = {
    connected: false,
    async connect() {
      state.calls.push('connect');
      server.connected = true;
      return server;
    },
    disconnect() {
      state.calls.push('disconnect');
      window.clearInterval(timer);
      if (!server.connected) return;
      server.connected = false;
      device.dispatchEvent(new Event('gattserverdisconnected'));
    },
    async getPrimaryService(uuid: string) {
      state.calls.push(`service ${uuid}`);
      if (uuid !== NUS) throw new DOMException('No Services matching UUID found in Device.', 'NotFoundError');
      return {
        async getCharacteristic(c: string) {
          if (c !== TX) throw new DOMException('No Characteristics matching UUID found in Service.', 'NotFoundError');
          return tx;
        },
      };
    },
  };
  const device = Object.assign(new EventTarget(), { name: 'Pitatto stand-in', gatt: server });
  const bluetooth = {
    async requestDevice() {
      state.calls.push('requestDevice');
      return device;
    },
  };
  Object.defineProperty(Navigator.prototype, 'bluetooth', { configurable: true, get: () => bluetooth });
  (window as unknown as { __fakeBluetooth: unknown }).__fakeBluetooth = { state };
}
