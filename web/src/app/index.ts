// The page's entry point (loaded by web/index.html): styles, then the app.
import './style.css';
import { PitattoApp } from './PitattoApp.ts';

const app = new PitattoApp();
void app.start();
