// The byte links: each yields chunks of protocol bytes to one pipeline (a FrameStream).
export { LinkConnectError, type ByteLink, type LinkCloseReason, type LinkEvents, type LinkKind } from './ByteLink.ts';
export { SerialLink, findWebSerial, SERIAL_DEFAULT_BAUD_BPS, type SerialLike, type SerialPortLike, type SerialLinkOptions } from './SerialLink.ts';
export {
  BluetoothLink, findWebBluetooth, NUS_SERVICE_UUID, NUS_TX_UUID, HM10_SERVICE_UUID, HM10_DATA_UUID,
  type BluetoothLike, type BluetoothDeviceLike, type BluetoothServerLike, type BluetoothServiceLike, type BluetoothCharacteristicLike,
} from './BluetoothLink.ts';
export { WebSocketLink, BRIDGE_DEFAULT_URL, type WebSocketLike, type WebSocketFactory, type WebSocketLinkOptions } from './WebSocketLink.ts';
export { DemoLink, type DemoLinkOptions } from './DemoLink.ts';
export { DemoSensor, DEMO_RATE_HZ, DEMO_SCENARIOS, type DemoScenario, type DemoSettings } from './DemoSensor.ts';
