/** An error the CLI reports as one line, `pitatto: <message>`, and exits with `code` (2: usage). */
export class CliError extends Error {
  readonly code: number;

  constructor(message: string, code = 2) {
    super(message);
    this.name = 'CliError';
    this.code = code;
  }
}
