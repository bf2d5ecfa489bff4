// Shared by the data-source tests: the error a promise rejects with.
import assert from "node:assert/strict";

/** Rejects with the error a promise rejects with (assert.rejects cannot return it). */
export async function failure(promise) {
  try {
    await promise;
  } catch (e) {
    return e;
  }
  assert.fail("expected a rejection");
}
