// A student's module that forgot to export act(), for tests/e2e/agent_page.test.mjs.
export function choose() {
  return 0;
}
