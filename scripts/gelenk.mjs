// `npm run gelenk -- ARGS`: builds (when needed) and runs the native gelenk CLI from the
// directory npm was started in, passing its exit status through.
import { spawnSync } from "node:child_process";
import { join } from "node:path";
import { coreRs } from "./lib.mjs";

const cargo = join(process.env.CARGO_HOME ?? join(process.env.HOME ?? "/root", ".cargo"), "bin", "cargo");
const result = spawnSync(
  cargo,
  ["run", "--quiet", "--manifest-path", join(coreRs, "Cargo.toml"), "-p", "gelenk-cli", "--", ...process.argv.slice(2)],
  { stdio: "inherit", cwd: process.env.INIT_CWD ?? process.cwd() },
);
if (result.error) console.error(`error: cannot run cargo (${result.error.message}); install Rust with rustup`);
process.exitCode = result.status ?? 1;
