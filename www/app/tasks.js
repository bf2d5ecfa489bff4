// The page's long pieces of work are cut into tasks: between two of them the browser paints and
// answers input, so no task holds the main thread for long (a long task: over 50 ms).

/** ms of work per task at most when a list is worked through in tasks (inTasks). */
export const TASK_BUDGET_MS = 4;

/**
 * A promise that resolves in a later task: scheduler.yield() where the browser has it (the page's
 * work then resumes before other queued tasks), a timeout of 0 otherwise.
 */
export function nextTask() {
  return globalThis.scheduler?.yield ? globalThis.scheduler.yield() : new Promise((resolve) => setTimeout(resolve, 0));
}

/**
 * Calls `fn(item)` for each of `items` in order, TASK_BUDGET_MS of them per task; stops before
 * the next item once `wanted()` is false (newer work replaces this one). Resolves to true when
 * every item was done.
 */
export async function inTasks(items, fn, wanted = () => true) {
  let i = 0;
  while (i < items.length) {
    const start = performance.now();
    while (i < items.length && performance.now() - start < TASK_BUDGET_MS) {
      if (!wanted()) return false;
      fn(items[i++]);
    }
    if (i < items.length) await nextTask();
  }
  return true;
}
