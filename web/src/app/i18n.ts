// The page's words in English and Japanese. Static text in index.html carries data-i18n="id"
// (its English is the page's default, so nothing flashes); the app builds every other message
// with t(id, vars). The choice is kept in localStorage; the first visit follows the browser.

export type Lang = 'en' | 'ja';

const en = {
  tagline: "One sensor's attitude, live or replayed",
  projector: 'Projector',
  projectorExit: 'Exit projector',
  projectorTitle: 'Full screen, large type, controls hidden: for a classroom projector',
  langToggle: '日本語',
  source: 'Source',
  baud: 'Baud',
  address: 'Address',
  srcSerial: 'USB serial',
  srcBluetooth: 'Bluetooth',
  srcDemo: 'Demo device',
  srcWebsocket: 'Bridge',
  notHere: '{source} (not in this browser)',
  connect: 'Connect',
  startDemo: 'Start demo',
  open: 'Open recording',
  disconnect: 'Disconnect',
  stopDemo: 'Stop demo',
  stopReplay: 'Stop replay',
  reconnect: 'Reconnect',
  restart: 'Restart',
  dismiss: 'Dismiss message',
  changeViewpoint: 'Change viewpoint',
  changeViewpointTitle: "From now on, show the motion in the sensor's axes at this instant",
  resetRegistration: 'Reset',
  resetRegistrationTitle: "Back to the first registration: the sensor's axes at boot",
  resetCamera: 'Reset camera',
  resetCameraTitle: 'Put the camera back',
  cameraPresets: 'Camera presets',
  camFront: 'Front',
  camFrontTitle: 'Look at the leg from the front (along y₀)',
  camSide: 'Side',
  camSideTitle: 'Look at the leg from the side (along z₀)',
  camTop: 'Top',
  camTopTitle: 'Look down on the leg from above (along x₀)',
  legSizes: 'Leg size',
  shankLength: 'Shank, cm',
  shankLengthTitle: 'Shank length from the sensor down to the ankle',
  footLength: 'Foot, cm',
  footLengthTitle: 'Foot length from heel to toe',
  legendE1: ' sensor x, up the shank',
  legendE2: ' sensor y, forward',
  legendE3: ' sensor z',
  legendAxes: ' axes',
  atBoot: 'at boot',
  atRegistration: 'at registration ({t})',
  now: 'now',
  loading: 'Loading the decoder…',
  noSourceYet: 'No source yet.',
  factSensor: 'Sensor',
  factFirmware: 'Firmware',
  factNominal: 'Nominal rate',
  factScale: 'Full scale',
  cRate: 'Measured rate',
  cFrames: 'Frames',
  cSamples: 'Samples',
  cLost: 'Lost',
  cCrc: 'CRC errors',
  cResyncs: 'Resyncs',
  cRestarts: 'Restarts',
  cTime: 'Device time',
  flagResting: 'Resting',
  flagBias: 'Bias calibrated',
  flagGyroSat: 'Gyro saturated',
  flagAccelSat: 'Accel saturated',
  flagFault: 'Sensor fault',
  lastEvent: 'Last event: ',
  none: 'none',
  plotGyro: 'Angular velocity',
  plotGyroHint: "(heavy: about the leg's axis)",
  plotAngles: 'Attitude angles',
  plotAnglesHint: '(Z-Y-X, display frame)',
  plotGyroX: 'x: about the leg (e1)',
  plotYaw: 'yaw about z₀',
  plotPitch: 'pitch about y₀',
  plotRoll: 'roll about the leg (e1)',
  privacy: 'Private: everything is decoded and drawn in this browser. Nothing you connect or open leaves this device.',
  // states
  notConnected: 'Not connected',
  idleHint: 'Connect a sensor, start the demo device or open a recording.',
  disconnected: 'Disconnected',
  replayStopped: 'Replay stopped',
  playing: 'Playing recording',
  finished: 'Recording finished',
  openFailed: 'Could not open the recording',
  decoderFailed: 'The decoder did not load',
  choosePort: 'Choose the sensor’s port…',
  chooseDevice: 'Choose the sensor…',
  connectingTo: 'Connecting to {name}…',
  startingDemo: 'Starting the demo device…',
  connectingBridge: 'Connecting to the bridge…',
  connectedBaud: 'Connected at {baud} baud',
  connectedTo: 'Connected to {name}',
  theSensor: 'the sensor',
  demoRunning: 'Demo device running',
  connectedBridge: 'Connected to the bridge',
  descSerial: 'Web Serial port at {baud} baud',
  descBluetooth: 'Web Bluetooth{name}{uart}',
  descDemo: 'The virtual sensor walking, in this browser (no hardware)',
  descBridge: 'Bridge at {url}',
  // banners
  noWebgl: 'The 3D view needs WebGL, which is off or missing in this browser. The stream is still decoded and counted below.',
  noDecoder: 'The WebAssembly decoder could not be loaded, so nothing can be decoded. Reload the page to try again. ({detail})',
  couldNotConnect: 'Could not connect: {detail}',
  couldNotOpen: 'Could not open {file}: {detail}',
  garbage: 'The link is delivering damaged data: {n} bad segments in the last second were dropped. The view keeps the last good attitude. Check the baud rate, the cable or the radio.',
  lostSerialState: 'Sensor disconnected',
  lostSerial: 'The sensor’s serial port went away: it was unplugged, powered off or out of range. Plug it back in, then press Reconnect.',
  readFailedState: 'Reading failed',
  readFailed: 'Reading from the serial port failed ({detail}). Press Reconnect to try again.',
  lostBleState: 'Bluetooth link lost',
  lostBle: 'The Bluetooth link to {name} dropped: it is off, asleep or out of range. Press Reconnect (no need to choose it again).',
  demoStoppedState: 'Demo device stopped',
  demoStopped: 'The demo device stopped ({detail}). Press Restart to start it again.',
  bridgeClosedState: 'Bridge closed',
  bridgeClosed: 'The bridge closed the connection ({detail}). Check that npm run bridge is still running, then press Reconnect.',
  unknownError: 'unknown error',
  noReason: 'no reason given',
  // support notes
  noteInsecure: 'USB serial and Bluetooth need a secure page: open this page over https:// or from localhost. The demo device, the bridge and recordings work here.',
  noteNeither: 'This browser can reach a sensor neither over USB (it has no Web Serial) nor over Bluetooth (no Web Bluetooth): Safari and every browser on iPhone and iPad lack both. You can still start the demo device, connect through the bridge running on a computer with the sensor (npm run bridge), or open a recording.',
  noteNoSerial: 'This browser has no Web Serial, so USB serial is off. Use Bluetooth, the demo device, the bridge (npm run bridge) or a recording.',
  noteNoBluetooth: 'This browser has no Web Bluetooth, so Bluetooth is off (Chrome on Linux needs it turned on in chrome://flags). Use USB serial, the demo device, the bridge or a recording.',
  // sensor models and events
  modelUnknown: 'unknown sensor',
  modelVirtual: 'virtual sensor',
  modelCode: 'sensor model {code}',
  unnamed: 'unnamed',
  evButton: 'button press',
  evMark: 'mark',
  evBoot: 'boot',
  evFault: 'sensor fault',
  evDropped: 'frames dropped on the device',
  evUnknown: 'unknown event',
  evCode: 'event kind {code}',
  eventAt: '{name} at {t} s',
};

export type MessageId = keyof typeof en;

const ja: Record<MessageId, string> = {
  tagline: '1つのセンサーの姿勢を、ライブでも記録からでも',
  projector: 'プロジェクター',
  projectorExit: 'プロジェクター終了',
  projectorTitle: '全画面・大きな文字・操作部なし：教室のプロジェクター向け',
  langToggle: 'English',
  source: '接続先',
  baud: 'ボーレート',
  address: 'アドレス',
  srcSerial: 'USBシリアル',
  srcBluetooth: 'Bluetooth',
  srcDemo: 'デモ機',
  srcWebsocket: 'ブリッジ',
  notHere: '{source}（このブラウザーでは不可）',
  connect: '接続',
  startDemo: 'デモ開始',
  open: '記録を開く',
  disconnect: '切断',
  stopDemo: 'デモ停止',
  stopReplay: '再生停止',
  reconnect: '再接続',
  restart: '再開',
  dismiss: 'メッセージを閉じる',
  changeViewpoint: '視点を変える',
  changeViewpointTitle: 'これ以降、この瞬間のセンサーの軸から見た動きを表示します',
  resetRegistration: 'リセット',
  resetRegistrationTitle: '最初のレジストレーション（起動時のセンサーの軸）に戻します',
  resetCamera: 'カメラを戻す',
  resetCameraTitle: 'カメラを元の位置に戻します',
  cameraPresets: 'カメラのプリセット',
  camFront: '正面',
  camFrontTitle: '脚を正面（y₀の方向）から見ます',
  camSide: '側面',
  camSideTitle: '脚を横（z₀の方向）から見ます',
  camTop: '上',
  camTopTitle: '脚を上（x₀の方向）から見下ろします',
  legSizes: '脚の大きさ',
  shankLength: 'すね (cm)',
  shankLengthTitle: 'センサーから足首までのすねの長さ',
  footLength: '足 (cm)',
  footLengthTitle: 'かかとからつま先までの足の長さ',
  legendE1: ' センサーx軸（すねに沿って上）',
  legendE2: ' センサーy軸（前）',
  legendE3: ' センサーz軸',
  legendAxes: ' 軸',
  atBoot: '起動時',
  atRegistration: 'レジストレーション時（{t}）',
  now: '現在',
  loading: 'デコーダーを読み込み中…',
  noSourceYet: 'まだ接続先がありません。',
  factSensor: 'センサー',
  factFirmware: 'ファームウェア',
  factNominal: '公称レート',
  factScale: 'フルスケール',
  cRate: '実測レート',
  cFrames: 'フレーム',
  cSamples: 'サンプル',
  cLost: '欠落',
  cCrc: 'CRCエラー',
  cResyncs: '再同期',
  cRestarts: '再起動',
  cTime: 'デバイス時刻',
  flagResting: '静止中',
  flagBias: 'バイアス補正済み',
  flagGyroSat: 'ジャイロ飽和',
  flagAccelSat: '加速度飽和',
  flagFault: 'センサー異常',
  lastEvent: '最後のイベント：',
  none: 'なし',
  plotGyro: '角速度',
  plotGyroHint: '（太線：脚の軸まわり）',
  plotAngles: '姿勢角',
  plotAnglesHint: '（Z-Y-X、表示座標系）',
  plotGyroX: 'x：脚の軸（e1）まわり',
  plotYaw: 'ヨー（z₀まわり）',
  plotPitch: 'ピッチ（y₀まわり）',
  plotRoll: 'ロール（脚の軸 e1 まわり）',
  privacy: 'プライバシー：デコードも描画もすべてこのブラウザー内で行います。接続したデータや開いたファイルがこの端末の外に出ることはありません。',
  notConnected: '未接続',
  idleHint: 'センサーを接続するか、デモ機を開始するか、記録を開いてください。',
  disconnected: '切断しました',
  replayStopped: '再生を停止しました',
  playing: '記録を再生中',
  finished: '再生が終わりました',
  openFailed: '記録を開けませんでした',
  decoderFailed: 'デコーダーを読み込めませんでした',
  choosePort: 'センサーのポートを選んでください…',
  chooseDevice: 'センサーを選んでください…',
  connectingTo: '{name} に接続中…',
  startingDemo: 'デモ機を起動中…',
  connectingBridge: 'ブリッジに接続中…',
  connectedBaud: '{baud} ボーで接続中',
  connectedTo: '{name} に接続中',
  theSensor: 'センサー',
  demoRunning: 'デモ機が動作中',
  connectedBridge: 'ブリッジに接続中',
  descSerial: 'Web Serial ポート（{baud} ボー）',
  descBluetooth: 'Web Bluetooth{name}{uart}',
  descDemo: '歩行する仮想センサー（このブラウザー内、ハードウェア不要）',
  descBridge: 'ブリッジ {url}',
  noWebgl: '3D表示には WebGL が必要ですが、このブラウザーでは無効か使えません。データのデコードと集計は下で続きます。',
  noDecoder: 'WebAssembly デコーダーを読み込めないため、デコードできません。ページを再読み込みしてください。（{detail}）',
  couldNotConnect: '接続できませんでした：{detail}',
  couldNotOpen: '{file} を開けませんでした：{detail}',
  garbage: 'リンクから壊れたデータが届いています：直近1秒で {n} 個の不正な区間を捨てました。表示は最後の正しい姿勢のままです。ボーレート、ケーブル、無線を確認してください。',
  lostSerialState: 'センサーが外れました',
  lostSerial: 'センサーのシリアルポートがなくなりました（抜けた、電源が切れた、または圏外）。挿し直してから「再接続」を押してください。',
  readFailedState: '読み取り失敗',
  readFailed: 'シリアルポートの読み取りに失敗しました（{detail}）。「再接続」を押してやり直してください。',
  lostBleState: 'Bluetooth 切断',
  lostBle: '{name} との Bluetooth 接続が切れました（電源オフ、スリープ、または圏外）。「再接続」を押してください（選び直しは不要です）。',
  demoStoppedState: 'デモ機停止',
  demoStopped: 'デモ機が止まりました（{detail}）。「再開」を押すと再び始まります。',
  bridgeClosedState: 'ブリッジ切断',
  bridgeClosed: 'ブリッジが接続を閉じました（{detail}）。npm run bridge が動いているか確かめてから「再接続」を押してください。',
  unknownError: '不明なエラー',
  noReason: '理由の通知なし',
  noteInsecure: 'USBシリアルと Bluetooth には安全なページが必要です。https:// か localhost で開いてください。デモ機、ブリッジ、記録はここでも使えます。',
  noteNeither: 'このブラウザーは USB（Web Serial なし）でも Bluetooth（Web Bluetooth なし）でもセンサーにつなげません。Safari と iPhone・iPad のすべてのブラウザーは両方とも未対応です。デモ機の開始、センサーをつないだパソコンで動かすブリッジ（npm run bridge）経由の接続、記録の再生は使えます。',
  noteNoSerial: 'このブラウザーには Web Serial がないため、USBシリアルは使えません。Bluetooth、デモ機、ブリッジ（npm run bridge）、記録を使ってください。',
  noteNoBluetooth: 'このブラウザーには Web Bluetooth がないため、Bluetooth は使えません（Linux の Chrome は chrome://flags で有効にする必要があります）。USBシリアル、デモ機、ブリッジ、記録を使ってください。',
  modelUnknown: '不明なセンサー',
  modelVirtual: '仮想センサー',
  modelCode: 'センサー型式 {code}',
  unnamed: '名前なし',
  evButton: 'ボタン押下',
  evMark: 'マーク',
  evBoot: '起動',
  evFault: 'センサー異常',
  evDropped: 'デバイス側でフレーム欠落',
  evUnknown: '不明なイベント',
  evCode: 'イベント種別 {code}',
  eventAt: '{name}（{t} 秒）',
};

/** Japanese texts of the links' connect errors, by link kind and error kind ({name}: the device). */
const jaConnectErrors: Record<string, string> = {
  'serial.cancelled': 'シリアルポートが選ばれませんでした。',
  'serial.blocked': 'このページでのシリアルポートへのアクセスをブラウザーが許可しませんでした。',
  'serial.open-failed': 'シリアルポートを開けませんでした（他のプログラムが使用中か、デバイスが外れています）。',
  'bluetooth.cancelled': 'Bluetooth デバイスが選ばれませんでした。',
  'bluetooth.blocked': 'このページでの Bluetooth をブラウザーが許可しませんでした。',
  'bluetooth.unsupported': 'この端末の Bluetooth はオフか、ありません。',
  'bluetooth.open-failed': '{name} に接続できませんでした。電源が入っていて近くにありますか？',
  'demo.open-failed': 'デモ機を起動できませんでした。',
  'demo.cancelled': '接続を取り消しました。',
  'websocket.open-failed': 'ブリッジに接続できませんでした。npm run bridge -- --sim は動いていますか？アドレスも確かめてください。',
  'websocket.blocked': 'ブラウザーがこのアドレスへの接続を拒否しました（https のページから ws:// は開けません）。',
  'websocket.cancelled': '接続を取り消しました。',
};

const MESSAGES: Record<Lang, Record<MessageId, string>> = { en, ja };
const STORAGE_KEY = 'pitatto.lang';

let _lang: Lang = 'en';

/** The language chosen before, else the browser's (Japanese for ja-*, else English). */
export function initialLang(): Lang {
  let stored: string | null = null;
  try {
    stored = localStorage.getItem(STORAGE_KEY);
  } catch {
    // storage may be off (private mode): follow the browser
  }
  if (stored === 'en' || stored === 'ja') return stored;
  return (navigator.languages?.[0] ?? navigator.language ?? 'en').toLowerCase().startsWith('ja') ? 'ja' : 'en';
}

export function currentLang(): Lang {
  return _lang;
}

/** Sets the language, remembers it and rewrites the page's static text. */
export function setLang(lang: Lang, root: Document = document): void {
  _lang = lang;
  try {
    localStorage.setItem(STORAGE_KEY, lang);
  } catch {
    // not kept: fine
  }
  root.documentElement.lang = lang;
  for (const el of root.querySelectorAll<HTMLElement>('[data-i18n]')) el.textContent = t(el.dataset.i18n as MessageId);
  for (const el of root.querySelectorAll<HTMLElement>('[data-i18n-title]')) el.title = t(el.dataset.i18nTitle as MessageId);
  for (const el of root.querySelectorAll<HTMLElement>('[data-i18n-label]')) el.setAttribute('aria-label', t(el.dataset.i18nLabel as MessageId));
}

/** The message `id` in the current language, with {name} placeholders filled from `vars`. */
export function t(id: MessageId, vars?: Record<string, string | number>): string {
  const text = MESSAGES[_lang][id] ?? en[id];
  return vars ? text.replace(/\{(\w+)\}/g, (m, k: string) => (k in vars ? String(vars[k]) : m)) : text;
}

/**
 * A link's connect error in the current language: the link's own English message, or the
 * Japanese text for its kind (the English detail appended when the table has none).
 */
export function connectErrorText(linkKind: string, errorKind: string, englishMessage: string, name: string): string {
  if (_lang === 'en') return englishMessage;
  const text = jaConnectErrors[`${linkKind}.${errorKind}`];
  return text ? text.replace('{name}', name || 'デバイス') : englishMessage;
}
