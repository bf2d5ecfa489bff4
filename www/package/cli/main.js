#!/usr/bin/env node
// The rgeofield command: `rgeofield COMMAND [arguments]`. Each command is a module with
// `summary`, `help` and `run(argv, io)` → exit status. Bad arguments: the message and the
// command's usage line on standard error, exit status 2; a file that cannot be read, loaded or
// written: "rgeofield COMMAND: FILE: message", exit status 1.
import { UsageError } from "./args.js";
import * as check from "./check.js";
import { InputError } from "./load.js";
import * as plan from "./plan.js";
import * as render from "./render.js";
import * as tiles from "./tiles.js";
import * as validate from "./validate.js";

const COMMANDS = { validate, check, plan, render, tiles };

const HELP = `Usage: rgeofield COMMAND [arguments]   (rgeofield COMMAND --help for each)

Drone airspace restrictions (RGeoJSON, ED-318, ED-269) as a potential field.

Commands:
${Object.entries(COMMANDS)
  .map(([name, c]) => `  ${name.padEnd(9)} ${c.summary}`)
  .join("\n")}`;

const io = {
  stderr: process.stderr,
  out: (text) => void process.stdout.write(text + "\n"),
  err: (text) => void process.stderr.write(text + "\n"),
};

async function main(argv) {
  const [name, ...rest] = argv;
  if (name === undefined || name === "--help" || name === "-h" || name === "help") {
    io.out(HELP);
    return name === undefined ? 2 : 0;
  }
  const command = COMMANDS[name];
  if (!command) {
    io.err(`rgeofield: unknown command "${name}"\n\n${HELP}`);
    return 2;
  }
  try {
    return (await command.run(rest, io)) ?? 0;
  } catch (e) {
    if (e instanceof UsageError) {
      io.err(`rgeofield ${name}: ${e.message}\n${command.help.split("\n")[0]}\n(rgeofield ${name} --help for more)`);
      return 2;
    }
    // A file not read or loaded, an error of the core (its kind), a file not written (its code).
    if (e instanceof InputError || typeof e?.kind === "string" || typeof e?.code === "string") {
      io.err(`rgeofield ${name}: ${e.message}`);
      return 1;
    }
    throw e;
  }
}

const code = await main(process.argv.slice(2));
// Ends now even when a tile worker is still up after a failure.
process.exitCode = code;
if (code !== 0) process.exit(code);
