// The page's entry point (loaded by web/index.html): styles, then the app.
import './style.css';
import { PitattoApp } from './PitattoApp.ts';
import { startClassroom } from './room/index.ts';

const app = new PitattoApp();
// the classroom: viewer mode for `#room=CODE`, else the teacher's panel
void app.start().then(() => startClassroom(app));
