// The confirmation page: the state comes by server-sent events, answers go by POST.
//
// Keys: Enter or Space = yes, Backspace or Escape = no. Scanning (single switch): the focus
// moves between Yes and No every `interval` seconds and Enter or Space chooses the focused
// one. A key press that comes within GUARD_MS of a new question, or a held key's repeats,
// answers nothing: a press meant for the last question must not answer the next.
"use strict";

const GUARD_MS = 500;
const INTERVALS = [0.5, 0.75, 1, 1.25, 1.5, 2, 2.5, 3, 4, 5];   // scanning steps, seconds
const token = new URLSearchParams(location.search).get("token");
const $ = (id) => document.getElementById(id);

// Timings the benchmark reads (intent.harness.serve.bench): what happened, when (ms).
const uiLog = (window.uiLog = []);
function mark(ev, extra) {
  uiLog.push(Object.assign({ t: performance.now(), ev }, extra || {}));
  if (uiLog.length > 2000) uiLog.shift();
}

const settings = {
  scanning: localStorage.getItem("scanning") === "1",
  interval: Number(localStorage.getItem("interval")) || 1.5,
  speech: localStorage.getItem("speech") === "1",
};
function save() {
  localStorage.setItem("scanning", settings.scanning ? "1" : "0");
  localStorage.setItem("interval", String(settings.interval));
  localStorage.setItem("speech", settings.speech ? "1" : "0");
}

function withToken(url) {
  if (!token) return url;
  return url + (url.includes("?") ? "&" : "?") + "token=" + encodeURIComponent(token);
}

async function api(path, body) {
  const opts = { headers: {} };
  if (body !== undefined) {
    opts.method = "POST";
    opts.headers["Content-Type"] = "application/json";
    opts.body = JSON.stringify(body);
  }
  if (token) opts.headers.Authorization = "Bearer " + token;
  let response;
  try {
    response = await fetch(path, opts);
  } catch (e) {
    showError("The server does not answer.");
    return null;
  }
  let data = null;
  try { data = await response.json(); } catch (e) { /* not JSON */ }
  if (!response.ok) {
    showError((data && data.error) || response.statusText);
    return null;
  }
  return data;
}

let errorTimer = null;
function showError(text) {
  const m = $("message");
  m.textContent = text;
  m.classList.add("error");
  clearTimeout(errorTimer);
  errorTimer = setTimeout(() => { m.classList.remove("error"); render(state, true); }, 5000);
}

// --- the state ----------------------------------------------------------------------
let state = null;
let shownId = null;     // the proposal on the screen
let shownAt = 0;        // when it appeared (performance.now())
let answering = false;  // an answer is on its way

function words(name) {
  return String(name).replace(/_/g, " ").replace(/([a-z0-9])([A-Z])/g, "$1 $2").toLowerCase();
}

function stepLabel(s) {
  let text = `${words(s.action)}: the ${words(s.object)}` + (s.part ? `'s ${words(s.part)}` : "");
  if (s.target) {
    text += s.target.object === "default" ? " → its place on the table"
      : ` → the ${words(s.target.object)}` + (s.target.part ? `'s ${words(s.target.part)}` : "");
  }
  return text;
}

function render(s, force) {
  if (!s) return;
  if (state && s.version < state.version && !force) return;   // an older answer than shown
  state = s;
  document.body.dataset.version = s.version;
  const running = s.execution.state === "running";
  const p = s.proposal;

  $("camera-panel").hidden = !s.sim;
  if (s.camera) { $("view").width = s.camera.width; $("view").height = s.camera.height; }
  $("selected").textContent = s.selected.length
    ? "Selected: " + s.selected.map(words).join(", then ")
    : (s.sim ? "Click an object in the camera view to point the laser at it." : "Nothing selected.");
  // "Not the knife": perception named something the user did not point at
  const nots = $("not-objects");
  nots.innerHTML = "";
  const selectionOpen = !s.accepted && !s.busy && !running;
  for (const name of selectionOpen ? s.selected : []) {
    const b = document.createElement("button");
    b.type = "button";
    b.className = "small not-object";
    b.dataset.object = name;
    b.textContent = `Not the ${words(name)}`;
    b.addEventListener("click", () => notObject(name));
    nots.appendChild(b);
  }
  nots.hidden = !nots.childElementCount;
  $("busy").textContent = s.busy ? s.busy[0].toUpperCase() + s.busy.slice(1) + "…"
    : (running ? "The arm is working…" : "");

  const sentence = $("sentence");
  if (p) {
    sentence.textContent = p.sentence;
  } else if (s.accepted && s.execution.state !== "idle") {
    sentence.textContent = s.accepted.sentence.replace(/\?$/, running ? "…" : ".");
  } else if (s.accepted) {
    sentence.textContent = "Yes: " + s.accepted.sentence.replace(/\?$/, ".");
  } else {
    sentence.textContent = s.selected.length ? "Nothing more to propose." : "Point at an object.";
  }
  sentence.dataset.id = p ? p.id : "";
  if (p && p.id !== shownId) {
    shownId = p.id;
    shownAt = performance.now();
    mark("proposal-shown", { id: p.id, rank: p.rank });
    speak(p);
    restartScan();
  } else if (!p && shownId !== null) {
    shownId = null;
    stopScan();
  }
  $("keys").textContent = p ? (p.of ? `Proposal ${p.rank} of ${p.of}. ` : "") +
    (settings.scanning ? "Scanning: Enter or Space chooses the ringed answer."
      : "Enter or Space: yes · Backspace or Escape: no") : "";

  if (!$("message").classList.contains("error")) $("message").textContent = s.message || "";

  // the arm's steps, each with its check
  const list = $("steps");
  list.innerHTML = "";
  if (s.accepted && s.execution.state !== "idle") {
    s.accepted.steps.forEach((step, i) => {
      const li = document.createElement("li");
      const done = s.execution.steps[i];
      li.textContent = stepLabel(step);
      if (done) {
        li.className = done.success ? "ok" : "bad";
        const why = document.createElement("span");
        why.className = "why";
        why.textContent = done.reason;
        li.appendChild(why);
      } else if (running && i === s.execution.steps.length) {
        li.className = "now";
      }
      list.appendChild(li);
    });
  }
  const ex = $("execution");
  ex.className = "status " + s.execution.state;
  ex.textContent = s.execution.state === "done" ? "Done."
    : s.execution.state === "failed" ? "It did not work: " +
      ((s.execution.steps.find((r) => !r.success) || {}).reason || "a step failed") : "";
  document.body.dataset.execution = s.execution.state;

  const refused = $("refused");
  refused.innerHTML = "";
  for (const r of s.refused) {
    const li = document.createElement("li");
    li.textContent = r.sentence;
    refused.appendChild(li);
  }
  $("refused-box").hidden = !s.refused.length;

  const select = $("user");
  const names = s.users.join("\n");
  if (select.dataset.names !== names) {
    select.innerHTML = "";
    for (const name of s.users) select.appendChild(new Option(name, name));
    select.dataset.names = names;
  }
  select.value = s.user;

  const free = !s.busy && !running;
  for (const id of ["clear", "reset", "add-user", "user"]) $(id).disabled = !free;
  $("reset").hidden = !s.sim;
  $("speech-box").hidden = !s.speech;
  updateAnswers();
  if (s.frame) wantFrame(s.frame);
}

function canAnswer() {
  return !!(state && state.proposal && !state.busy && state.execution.state !== "running"
    && !answering);
}

function updateAnswers() {
  const ok = canAnswer();
  $("yes").disabled = !ok;
  $("no").disabled = !ok;
  // while the arm works on a yes (and after), the steps take the answers' place
  $("answers").hidden = !!(state && !state.proposal && state.execution.state !== "idle");
  $("answers").classList.toggle("scan-on", settings.scanning && ok);
}

async function answer(yes, how) {
  if (!canAnswer()) return;
  const id = state.proposal.id;
  answering = true;
  updateAnswers();
  const button = $(yes ? "yes" : "no");
  button.classList.add("chosen");
  setTimeout(() => button.classList.remove("chosen"), 300);
  mark("answer-sent", { yes, id, how, frame: state.frame });
  const s = await api("/api/answer", { yes, id });
  answering = false;
  if (s) render(s); else updateAnswers();
}

async function notObject(name) {
  mark("not-object-sent", { object: name });
  const s = await api("/api/not", { object: name });
  if (s) render(s);
}

// --- keys and scanning --------------------------------------------------------------
let scanTimer = null;
let scanFocus = "yes";

let scanning = false;   // the focus is moving: scanning is on and a question waits

function applyFocus() {
  $("yes").classList.toggle("scan-focus", scanning && scanFocus === "yes");
  $("no").classList.toggle("scan-focus", scanning && scanFocus === "no");
  document.body.dataset.scanFocus = scanning ? scanFocus : "";
}

function stopScan() {
  clearInterval(scanTimer);
  scanTimer = null;
  scanning = false;
  applyFocus();
}

function restartScan() {
  stopScan();
  scanFocus = "yes";
  if (!settings.scanning || !state || !state.proposal) return;
  scanning = true;
  applyFocus();
  scanTimer = setInterval(() => {
    scanFocus = scanFocus === "yes" ? "no" : "yes";
    applyFocus();
    mark("scan", { focus: scanFocus });
  }, settings.interval * 1000);
}

const YES_KEYS = ["Enter", " "];
const NO_KEYS = ["Backspace", "Escape"];

document.addEventListener("keydown", (e) => {
  if (e.target.matches && e.target.matches("input[type=text], select")) return;
  const yesKey = YES_KEYS.includes(e.key);
  const noKey = NO_KEYS.includes(e.key);
  if (!yesKey && !noKey) return;
  e.preventDefault();                       // no button click, no "back" in the history
  if (e.repeat || performance.now() - shownAt < GUARD_MS) return;
  if (scanning && yesKey) answer(scanFocus === "yes", "switch");
  else answer(yesKey, "key");
});
document.addEventListener("keyup", (e) => {
  if (e.target.matches && e.target.matches("input[type=text], select")) return;
  if (YES_KEYS.includes(e.key)) e.preventDefault();
});

$("yes").addEventListener("click", () => answer(true, "click"));
$("no").addEventListener("click", () => answer(false, "click"));

// --- settings -----------------------------------------------------------------------
function showSettings() {
  $("scanning").checked = settings.scanning;
  $("speech").checked = settings.speech;
  $("interval").textContent = settings.interval + " s";
  $("interval-box").hidden = !settings.scanning;
  document.body.classList.toggle("scanning", settings.scanning);
}
$("scanning").addEventListener("change", (e) => {
  settings.scanning = e.target.checked;
  save(); showSettings(); restartScan(); render(state, true);
  e.target.blur();
});
$("speech").addEventListener("change", (e) => {
  settings.speech = e.target.checked;
  save(); showSettings();
  if (settings.speech && state && state.proposal) speak(state.proposal);
  e.target.blur();
});
function stepInterval(by) {
  let k = INTERVALS.indexOf(settings.interval);
  if (k < 0) k = INTERVALS.indexOf(1.5);
  settings.interval = INTERVALS[Math.max(0, Math.min(INTERVALS.length - 1, k + by))];
  save(); showSettings(); restartScan();
}
$("slower").addEventListener("click", () => stepInterval(+1));
$("faster").addEventListener("click", () => stepInterval(-1));

function speak(p) {
  if (!settings.speech || !state || !state.speech) return;
  const voice = $("voice");
  voice.src = withToken("/api/speech.wav?id=" + p.id);
  voice.play().catch(() => { /* no sound device, or not allowed yet */ });
}

// --- users, the table ---------------------------------------------------------------
$("user").addEventListener("change", async (e) => {
  const s = await api("/api/user", { name: e.target.value });
  if (s) render(s);
});
async function addUser() {
  const name = $("new-user").value.trim();
  if (!name) return;
  const s = await api("/api/user", { name });
  if (s) { $("new-user").value = ""; render(s); }
}
$("add-user").addEventListener("click", addUser);
$("new-user").addEventListener("keydown", (e) => { if (e.key === "Enter") addUser(); });
$("clear").addEventListener("click", async () => {
  const s = await api("/api/point", { objects: [] });
  if (s) render(s);
});
$("reset").addEventListener("click", async () => {
  const s = await api("/api/reset", {});
  if (s) render(s);
});

// --- the camera view ----------------------------------------------------------------
$("view").addEventListener("click", async (e) => {
  if (!state || !state.sim) return;
  const img = e.currentTarget;
  const box = img.getBoundingClientRect();
  const x = ((e.clientX - box.left) * img.naturalWidth) / box.width;
  const y = ((e.clientY - box.top) * img.naturalHeight) / box.height;
  mark("point-sent", { x, y });
  const s = await api("/api/point", { x: Math.round(x * 10) / 10, y: Math.round(y * 10) / 10 });
  if (s) render(s);
});

let frameWanted = 0;
let frameShown = 0;
let frameLoading = false;
let frameUrl = null;

function wantFrame(n) {
  if (n > frameWanted) frameWanted = n;
  if (!frameLoading) loadFrame();
}

// Only the newest picture is fetched; pictures that came while one was loading are skipped.
async function loadFrame() {
  if (frameWanted <= frameShown) return;
  frameLoading = true;
  try {
    const headers = token ? { Authorization: "Bearer " + token } : {};
    const response = await fetch("/api/frame.png?n=" + frameWanted, { headers, cache: "no-store" });
    if (response.ok) {
      const n = Number(response.headers.get("X-Frame")) || frameWanted;
      const url = URL.createObjectURL(await response.blob());
      const img = $("view");
      await new Promise((done) => { img.onload = done; img.onerror = done; img.src = url; });
      if (frameUrl) URL.revokeObjectURL(frameUrl);
      frameUrl = url;
      frameShown = Math.max(frameShown, n);
      if (frameWanted < frameShown) frameWanted = frameShown;
      document.body.dataset.frame = frameShown;
      mark("frame-shown", { n, execution: state ? state.execution.state : null });
    } else {
      frameShown = frameWanted;   // nothing to show (no camera): do not ask again
    }
  } catch (e) {
    await new Promise((done) => setTimeout(done, 500));
  }
  frameLoading = false;
  if (frameWanted > frameShown) loadFrame();
}

// --- the push channel ---------------------------------------------------------------
function connect() {
  const events = new EventSource(withToken("/api/events"));
  events.addEventListener("state", (e) => render(JSON.parse(e.data)));
  events.addEventListener("frame", (e) => wantFrame(JSON.parse(e.data).frame));
  events.onopen = () => { document.body.dataset.connected = "1"; };
  events.onerror = () => { document.body.dataset.connected = "0"; };
}

showSettings();
api("/api/state").then((s) => { if (s) render(s); connect(); });
