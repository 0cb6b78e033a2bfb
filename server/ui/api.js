// The daemon's HTTP API as the dashboard uses it: same origin only, an optional bearer token
// (kept in sessionStorage), problem+json errors turned into ApiError, and the connection state
// ("connected", "disconnected", "unauthorized", "forbidden") reported to one listener.

const TOKEN_KEY = "handeye.token";
const TIMEOUT_MS = 5000;

export class ApiError extends Error {
  constructor(status, problem) {
    const detail = problem && (problem.detail || problem.title);
    super(detail || `HTTP ${status}`);
    this.status = status;
    this.problem = problem || null;
  }
}

// status 0: the daemon did not answer (network error or timeout).
export class Disconnected extends ApiError {
  constructor(cause) {
    super(0, { title: "daemon not answering", detail: String(cause) });
  }
}

let connectionListener = () => {};
let connection = "unknown";

export function onConnectionChange(fn) {
  connectionListener = fn;
}

function setConnection(state, detail) {
  if (state === connection && state !== "forbidden") return;
  connection = state;
  connectionListener(state, detail);
}

export function connectionState() {
  return connection;
}

export function getToken() {
  try {
    return sessionStorage.getItem(TOKEN_KEY) || "";
  } catch {
    return "";
  }
}

export function setToken(token) {
  try {
    if (token) sessionStorage.setItem(TOKEN_KEY, token);
    else sessionStorage.removeItem(TOKEN_KEY);
  } catch {
    // Storage disabled: the token lives until the page is closed.
  }
}

// One request. Resolves to {status, etag, body} (body null on 304 or 204); rejects with
// Disconnected when the daemon does not answer, ApiError for a problem answer.
export async function request(method, path, { body, etag } = {}) {
  const headers = { Accept: "application/json" };
  const token = getToken();
  if (token) headers.Authorization = `Bearer ${token}`;
  if (etag) headers["If-None-Match"] = etag;
  if (body !== undefined) headers["Content-Type"] = "application/json";
  const controller = new AbortController();
  const timer = setTimeout(() => controller.abort(), method === "POST" ? 60000 : TIMEOUT_MS);
  let res;
  try {
    res = await fetch(path, {
      method,
      headers,
      body: body === undefined ? undefined : JSON.stringify(body),
      cache: "no-store",
      signal: controller.signal,
    });
  } catch (e) {
    setConnection("disconnected", String(e));
    throw new Disconnected(e);
  } finally {
    clearTimeout(timer);
  }
  if (res.status === 401 || res.status === 403) {
    const problem = await res.json().catch(() => null);
    setConnection(res.status === 401 ? "unauthorized" : "forbidden", problem && problem.detail);
    throw new ApiError(res.status, problem);
  }
  setConnection("connected");
  const tag = res.headers.get("ETag");
  if (res.status === 304 || res.status === 204)
    return { status: res.status, etag: tag, body: null };
  const text = await res.text();
  let parsed = null;
  try {
    parsed = text ? JSON.parse(text) : null;
  } catch {
    parsed = null;
  }
  if (!res.ok) throw new ApiError(res.status, parsed);
  return { status: res.status, etag: tag, body: parsed, text };
}

export const get = (path, opts) => request("GET", path, opts);

// Every page of a paginated list (`key` is "sessions", "pairs" or "solves"), up to `max` items.
export async function getAll(path, key, max = 20000) {
  const items = [];
  let cursor = null;
  do {
    const sep = path.includes("?") ? "&" : "?";
    const url = `${path}${sep}limit=1000${cursor ? `&cursor=${encodeURIComponent(cursor)}` : ""}`;
    const { body } = await get(url);
    items.push(...body[key]);
    cursor = body.next_cursor;
  } while (cursor && items.length < max);
  return items;
}

export const sessionPath = (id) => `/v1/sessions/${encodeURIComponent(id)}`;
