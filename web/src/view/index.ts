// The three.js view: draws an attitude, knows nothing of links, frames or the page's state.
export { AttitudeScene } from './AttitudeScene.ts';
