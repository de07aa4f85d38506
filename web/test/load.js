// Loads the wasm build (web/pkg/, made by scripts/wasm) into node.
import { readFileSync } from "node:fs";
import * as pk from "../pkg/pourkit_wasm.js";

pk.initSync({ module: readFileSync(new URL("../pkg/pourkit_wasm_bg.wasm", import.meta.url)) });

export default pk;
