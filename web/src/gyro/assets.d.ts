// Vite's `?url` import: the URL of an asset emitted with the build (used by core.ts).
declare module '*.wasm?url' {
  const url: string;
  export default url;
}
