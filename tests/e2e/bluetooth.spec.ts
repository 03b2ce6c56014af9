// "Bluetooth" through Chromium's own Web Bluetooth stack, with the radio emulated by CDP's
// BluetoothEmulation: the chooser (DeviceAccess), GATT connect, service discovery and subscribe
// all run for real, as does a dropped link and the one-click reconnect. The emulation cannot push
// notifications, so the data path (20-byte notifications -> decoder) is covered by a stand-in
// `navigator.bluetooth` at the lowest layer, replaying the virtual sensor's bytes.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { expect, test, type CDPSession, type Page } from '@playwright/test';
import { installFakeBluetooth, type FakeBluetoothState } from './fakeBluetooth.ts';
import { connectionState, openPage, readHook, watchErrors } from './helpers.ts';
import { SHOTS_DIR, maxAbsDiff, recording } from './recordings.ts';

const NUS = '6e400001-b5a3-f393-e0a9-e50e24dcca9e';
const NUS_TX = '6e400003-b5a3-f393-e0a9-e50e24dcca9e';
const NUS_RX = '6e400002-b5a3-f393-e0a9-e50e24dcca9e';
const CCCD = '00002902-0000-1000-8000-00805f9b34fb';
const ADDRESS = '09:09:09:09:09:01';
const NAME = 'Pitatto NUS';

// Web Bluetooth is behind a flag on Linux
test.use({
  launchOptions: {
    executablePath: '/usr/bin/chromium',
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', '--enable-features=WebBluetooth'],
  },
});

/**
 * The peripheral's GATT database: NUS with TX (notify, with its CCCD: subscribing writes it) and RX.
 * The emulation forgets it when the link is dropped, so the spec adds it again before reconnecting.
 */
async function addGatt(browser: CDPSession): Promise<void> {
  const { serviceId } = await browser.send('BluetoothEmulation.addService', { address: ADDRESS, serviceUuid: NUS });
  const { characteristicId } = await browser.send('BluetoothEmulation.addCharacteristic', { serviceId, characteristicUuid: NUS_TX, properties: { notify: true } });
  await browser.send('BluetoothEmulation.addDescriptor', { characteristicId, descriptorUuid: CCCD });
  await browser.send('BluetoothEmulation.addCharacteristic', { serviceId, characteristicUuid: NUS_RX, properties: { write: true, writeWithoutResponse: true } });
}

/** The browser session that holds the emulated adapter; one per test, ended after it (the browser is shared). */
let emulation: CDPSession | null = null;

test.afterEach(async () => {
  await emulation?.send('BluetoothEmulation.disable').catch(() => undefined);
  await emulation?.detach().catch(() => undefined);
  emulation = null;
});

/** The browser-wide emulated adapter, powered on. */
async function enableEmulation(page: Page): Promise<CDPSession> {
  const browser = await page.context().browser()!.newBrowserCDPSession();
  emulation = browser;
  await browser.send('BluetoothEmulation.enable', { state: 'powered-on', leSupported: true });
  return browser;
}

/** The emulated peripheral: answers every GATT and subscribe request with success, and logs them. */
async function emulatePeripheral(page: Page): Promise<{ browser: CDPSession; log: string[] }> {
  const browser = await enableEmulation(page);
  const log: string[] = [];
  await browser.send('BluetoothEmulation.simulatePreconnectedPeripheral', { address: ADDRESS, name: NAME, manufacturerData: [], knownServiceUuids: [NUS] });
  await addGatt(browser);
  browser.on('BluetoothEmulation.gattOperationReceived', (e) => {
    log.push(`gatt ${e.type}`);
    void browser.send('BluetoothEmulation.simulateGATTOperationResponse', { address: e.address, type: e.type, code: 0 });
  });
  browser.on('BluetoothEmulation.descriptorOperationReceived', (e) => {
    log.push(`descriptor ${e.type}`);
    void browser.send('BluetoothEmulation.simulateDescriptorOperationResponse', { descriptorId: e.descriptorId, type: e.type, code: 0 });
  });
  browser.on('BluetoothEmulation.characteristicOperationReceived', (e) => {
    log.push(`characteristic ${e.type}`);
    void browser.send('BluetoothEmulation.simulateCharacteristicOperationResponse', { characteristicId: e.characteristicId, type: e.type, code: 0 });
  });

  // the chooser: advertise once the scan has started, then pick the device (the prompt fires twice)
  const pageSession = await page.context().newCDPSession(page);
  await pageSession.send('DeviceAccess.enable');
  let advertised = false;
  let selected = false;
  pageSession.on('DeviceAccess.deviceRequestPrompted', (e) => {
    log.push(`prompt ${e.devices.map((d) => d.name).join(',')}`);
    if (e.devices.length > 0 && !selected) {
      selected = true;
      void pageSession.send('DeviceAccess.selectPrompt', { id: e.id, deviceId: e.devices[0].id });
    } else if (!advertised) {
      advertised = true;
      void browser.send('BluetoothEmulation.simulateAdvertisement', {
        entry: { deviceAddress: ADDRESS, rssi: -50, scanRecord: { name: NAME, uuids: [NUS], appearance: 0, txPower: 0, manufacturerData: [] } },
      });
    }
  });
  return { browser, log };
}

test('Web Bluetooth (emulated radio): chooser, connect, discovery, subscribe; a dropped link shows a banner and reconnects in one click', async ({ page }) => {
  const errors = watchErrors(page);
  await openPage(page);
  const { browser, log } = await emulatePeripheral(page);
  await page.locator('#source-kind').selectOption('bluetooth');
  await page.locator('#connect').click();
  await expect(page.locator('#connection')).toHaveAttribute('data-state', 'connected');
  await expect(page.locator('#connection')).toHaveText(`Connected to ${NAME}`);
  await expect(page.locator('#source-kind')).toBeDisabled();
  // the page found the Nordic UART service and subscribed to its TX characteristic
  await expect(page.locator('p#source')).toHaveText(`Web Bluetooth: ${NAME} (Nordic UART)`);
  expect(log).toContain('gatt connection');
  expect(log).toContain('gatt discovery');
  expect(log).toContain('characteristic subscribe-to-notifications');
  await page.screenshot({ path: join(SHOTS_DIR, 'bluetooth-connected.png') });

  // the radio link drops
  await browser.send('BluetoothEmulation.simulateGATTDisconnection', { address: ADDRESS });
  const banner = page.locator('#banner');
  await expect(banner).toBeVisible();
  await expect(banner).toContainText(`The Bluetooth link to ${NAME} dropped`);
  expect(await connectionState(page)).toBe('lost');
  await page.screenshot({ path: join(SHOTS_DIR, 'bluetooth-dropped.png') });

  // one click: the same device again, without the chooser
  const prompts = log.filter((l) => l.startsWith('prompt')).length;
  const connects = log.filter((l) => l === 'gatt connection').length;
  await addGatt(browser);
  await page.locator('#banner-action').click();
  await expect(page.locator('#connection')).toHaveAttribute('data-state', 'connected');
  await expect(banner).toBeHidden();
  expect(log.filter((l) => l.startsWith('prompt')).length, 'no chooser on reconnect').toBe(prompts);
  expect(log.filter((l) => l === 'gatt connection').length).toBe(connects + 1);

  // Disconnect ends it cleanly
  await page.locator('#disconnect').click();
  await expect(page.locator('#connection')).toHaveAttribute('data-state', 'idle');
  await expect(banner).toBeHidden();
  await expect(page.locator('#connect')).toBeEnabled();
  expect(errors).toEqual([]);
});

test('Web Bluetooth (emulated radio): closing the chooser is a plain note and leaves the page usable', async ({ page }) => {
  const errors = watchErrors(page);
  await openPage(page);
  await enableEmulation(page);
  const pageSession = await page.context().newCDPSession(page);
  await pageSession.send('DeviceAccess.enable');
  pageSession.on('DeviceAccess.deviceRequestPrompted', (e) => void pageSession.send('DeviceAccess.cancelPrompt', { id: e.id }));
  await page.locator('#source-kind').selectOption('bluetooth');
  await page.locator('#connect').click();
  await expect(page.locator('#banner')).toContainText('No Bluetooth device was chosen');
  await expect(page.locator('#banner')).toHaveAttribute('data-tone', 'info');
  await expect(page.locator('#banner-action')).toBeHidden();
  expect(await connectionState(page)).toBe('idle');
  await expect(page.locator('#connect')).toBeEnabled();
  expect(errors).toEqual([]);
});

test('Bluetooth data path: the walk in 20-byte notifications decodes as `cli decode` does', async ({ page }) => {
  test.setTimeout(45_000);
  const walk = recording('walk-twist');
  const errors = watchErrors(page);
  await page.addInitScript(installFakeBluetooth, { bytes_b64: readFileSync(walk.path).toString('base64'), notifyBytes: 20, bytesPerMs: 20 });
  await openPage(page);
  await page.locator('#source-kind').selectOption('bluetooth');
  await page.locator('#connect').click();
  await expect(page.locator('#connection')).toHaveAttribute('data-state', 'connected');
  await page.waitForFunction((n) => window.__pitatto!.stats().bytes === n, walk.expected.totals.bytes, { timeout: 30_000 });
  expect((await readHook(page)).samples).toBe(walk.expected.totals.samples);
  const fake = await page.evaluate(() => (window as unknown as { __fakeBluetooth: { state: FakeBluetoothState } }).__fakeBluetooth.state);
  expect(fake.calls.slice(0, 4)).toEqual(['requestDevice', 'connect', `service ${NUS}`, 'startNotifications']);
  expect(fake.notifications).toBe(Math.ceil(walk.expected.totals.bytes / 20));
  const hook = await readHook(page);
  expect(hook.stats.bytes).toBe(walk.expected.totals.bytes);
  expect(hook.stats.frames).toBe(walk.expected.totals.frames);
  expect(hook.stats.lost + hook.stats.crcErrors + hook.stats.resyncs).toBe(walk.expected.totals.resyncs);
  expect(maxAbsDiff(hook.lastE123!, walk.expected.lastE123!)).toBeLessThanOrEqual(1e-6);
  expect(errors).toEqual([]);
});
