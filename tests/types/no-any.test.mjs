// No `any` in the package's public type declarations: every .d.ts of pkg/ parsed with the
// TypeScript compiler, each `any` keyword reported with its file, line and declaration.
import assert from "node:assert/strict";
import { readdir, readFile } from "node:fs/promises";
import { createRequire } from "node:module";
import { join, relative } from "node:path";
import { test } from "node:test";
import { PKG, ROOT } from "../js/helpers.mjs";

const require = createRequire(join(ROOT, "www", "package.json"));
const ts = require("typescript");

/** The .d.ts files under `dir`. */
async function declarations(dir) {
  const out = [];
  for (const entry of await readdir(dir, { withFileTypes: true, recursive: true })) {
    if (entry.isFile() && entry.name.endsWith(".d.ts")) out.push(join(entry.parentPath ?? entry.path, entry.name));
  }
  return out.sort();
}

/** Every `any` of a declaration file: "file:line: text of the enclosing member". */
export function anyKeywords(file, text) {
  const source = ts.createSourceFile(file, text, ts.ScriptTarget.Latest, true);
  const found = [];
  const visit = (node) => {
    if (node.kind === ts.SyntaxKind.AnyKeyword) {
      const { line } = source.getLineAndCharacterOfPosition(node.getStart(source));
      let member = node;
      while (member.parent && !ts.isSourceFile(member.parent) && !ts.isInterfaceDeclaration(member.parent) && !ts.isClassDeclaration(member.parent)) member = member.parent;
      found.push(`${file}:${line + 1}: ${member.getText(source).split("\n")[0]}`);
    }
    ts.forEachChild(node, visit);
  };
  visit(source);
  return found;
}

test("the check finds `any` wherever it is written", () => {
  const sample = "export interface A { f(x: any): void; g: Array<any> }\nexport declare function h(): Promise<any>;\n";
  assert.equal(anyKeywords("sample.d.ts", sample).length, 3);
  assert.deepEqual(anyKeywords("sample.d.ts", "export type T = { many: number; anyway: unknown };"), []);
});

test("no `any` in the public .d.ts files of pkg/", async () => {
  const files = await declarations(PKG);
  const names = files.map((f) => relative(PKG, f));
  for (const entry of ["rgeofield.d.ts", "node/index.d.ts", "node/rgeofield.d.ts", "leaflet.d.ts", "sources.d.ts", "timezones.d.ts"]) {
    assert.ok(names.includes(entry), `${entry} is checked`);
  }
  const found = [];
  for (const file of files) found.push(...anyKeywords(relative(PKG, file), await readFile(file, "utf8")));
  assert.deepEqual(found, []);
});
