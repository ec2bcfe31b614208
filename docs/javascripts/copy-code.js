// The copy button of a Python session block copies the code alone: the lines after the
// ">>> " and "... " prompts, without the prompts and without the output lines, so that what is
// pasted runs. Material's copy button copies its data-clipboard-text where it has one; this
// sets it as the button is pressed, before Material's own handler reads it.
function codeOfSession(text) {
  const lines = text.replace(/\n$/, "").split("\n");
  if (!lines.some((line) => line.startsWith(">>>"))) {
    return null;
  }
  const code = [];
  for (const line of lines) {
    if (line.startsWith(">>> ") || line.startsWith("... ")) {
      code.push(line.slice(4));
    } else if (line === ">>>" || line === "...") {
      code.push("");
    }
  }
  return code.join("\n") + "\n";
}

if (typeof module !== "undefined") {
  module.exports = { codeOfSession };  // for the docs' test, under Node
}

if (typeof document !== "undefined") document.addEventListener("click", (event) => {
  const button = event.target.closest("[data-clipboard-target]");
  if (button === null) {
    return;
  }
  const block = document.querySelector(button.getAttribute("data-clipboard-target"));
  const code = block === null ? null : codeOfSession(block.textContent);
  if (code === null) {
    button.removeAttribute("data-clipboard-text");
  } else {
    button.setAttribute("data-clipboard-text", code);
  }
}, true);
