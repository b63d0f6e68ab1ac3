// A student's agent with a bug on its fifth step, for tests/e2e/agent_page.test.mjs.
export function act(obs, info) {
  if (info.step === 4) {
    const table = null;
    return table.best; // line 5: TypeError
  }
  return 2;
}
