// The "New session" form: creates a session (POST /v1/sessions) and, when a dataset file is
// chosen (the document `handeye solve` reads), uploads its pairs in one atomic batch, so that a
// person without curl can calibrate. The dataset's own configuration, units, pairing and frames
// take precedence over the form's choices.

import { request, sessionPath } from "./api.js";

const DATASET_SETTINGS = ["configuration", "units", "pairing", "frames"];

// The POST /v1/sessions body from the form's fields and the parsed dataset (or null).
export function sessionBody(fields, dataset) {
  const body = {
    name: fields.name || (dataset && dataset.name) || "dashboard session",
    configuration: fields.configuration,
    units: { length: fields.length, angle: fields.angle },
  };
  for (const key of DATASET_SETTINGS) {
    if (dataset && dataset[key] !== undefined) body[key] = dataset[key];
  }
  return body;
}

// A problem's first field error, else its detail.
function problemText(error) {
  const problem = error.problem || {};
  const first = (problem.errors || [])[0];
  const detail = problem.detail || error.message;
  if (first) return `${detail}: ${first.path || "(body)"} ${first.message}`;
  return problem.detail || error.message;
}

async function readDataset(file) {
  if (!file) return null;
  let dataset;
  try {
    dataset = JSON.parse(await file.text());
  } catch (e) {
    throw new Error(`${file.name} is not JSON: ${e.message}`);
  }
  if (!dataset || !Array.isArray(dataset.pairs)) {
    throw new Error(`${file.name} is not a dataset document: it has no "pairs" array`);
  }
  return dataset;
}

export function setUpCreateForm(onCreated) {
  const form = document.querySelector("#new-session-form");
  const status = document.querySelector("#new-session-status");
  const say = (text, level) => {
    status.textContent = text;
    status.className = `hint small ${level ? `level-${level}` : "muted"}`;
  };
  form.addEventListener("submit", async (e) => {
    e.preventDefault();
    const button = form.querySelector("button[type=submit]");
    button.disabled = true;
    try {
      const dataset = await readDataset(form.elements.file.files[0]);
      // namedItem(): `form.elements.length` is the number of controls, not the "length" select.
      const field = (name) => form.elements.namedItem(name).value.trim();
      const fields = Object.fromEntries(
        ["name", "configuration", "length", "angle"].map((k) => [k, field(k)]),
      );
      say("Creating the session…");
      const created = await request("POST", "/v1/sessions", { body: sessionBody(fields, dataset) });
      const id = created.body.id;
      if (dataset) {
        say(`Session ${id} created; uploading ${dataset.pairs.length} pairs…`);
        const path = `${sessionPath(id)}/poses`;
        const stored = await request("POST", path, { body: { pairs: dataset.pairs } });
        say(`Session ${id}: ${stored.body.accepted} pairs stored.`, "good");
      } else {
        say(`Session ${id} created: a controller can post its pairs now.`, "good");
      }
      form.reset();
      onCreated(id);
    } catch (err) {
      say(err.problem ? problemText(err) : err.message, "bad");
    } finally {
      button.disabled = false;
    }
  });
}
