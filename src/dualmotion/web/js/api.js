// The JSON API of `dualmotion serve` (ARCHITECTURE.md, "HTTP API"): one small
// function per endpoint. Every failure becomes an ApiError whose message is
// readable as it stands, so callers can show it in a toast.
//
//   const { matches } = await queryGlobal({ points, camera, partial: true });
//   const motion = await compose({ global: { window, placement }, limbs: {} });
//   const { sequences } = await querySequence({ points, camera, partial: false });

export class ApiError extends Error {
  constructor(message, status) {
    super(message);
    this.name = 'ApiError';
    this.status = status;
  }
}

// FastAPI answers 422 with a list of {loc, msg}; everything else with a string.
function describe(detail) {
  if (typeof detail === 'string') return detail;
  if (Array.isArray(detail)) {
    return detail.map((d) => `${(d.loc || []).filter((p) => p !== 'body').join('.')}: ${d.msg}`).join('; ');
  }
  return JSON.stringify(detail);
}

// Called on every 401 (a server beyond its machine asking for its access token): sign_in.js's panel.
let unauthorized = () => {};
export function onUnauthorized(handler) {
  unauthorized = handler;
}

async function request(method, path, body, { signal, keepalive = false, bytes = false } = {}) {
  const init = { method, signal, keepalive, headers: {} };
  if (body instanceof FormData) {
    init.body = body;
  } else if (body !== undefined) {
    init.body = JSON.stringify(body);
    init.headers['Content-Type'] = 'application/json';
  }
  let response;
  try {
    response = await fetch(path, init);
  } catch (error) {
    if (error.name === 'AbortError') throw error;
    throw new ApiError(`The server cannot be reached (${method} ${path}). Is "dualmotion serve" still running?`, 0);
  }
  if (!response.ok) {
    if (response.status === 401) unauthorized();
    let message = `${response.status} ${response.statusText}`;
    try {
      message = describe((await response.json()).detail);
    } catch { /* not JSON: keep the status line */ }
    throw new ApiError(message, response.status);
  }
  if (bytes) return response.arrayBuffer();
  return response.status === 204 ? null : response.json();
}

const post = (path, body, options) => request('POST', path, body, options);
const get = (path, options) => request('GET', path, undefined, options);

export const info = () => get('/api/info');
export const restPose = () => get('/api/rest-pose');
// Binary glTF (skeleton, mannequin mesh, animation) as an ArrayBuffer.
export const restPoseGlb = () => request('GET', '/api/rest-pose.glb', undefined, { bytes: true });

// Every stroke query takes optional `times` (seconds, one per point), `time_scale` and `words`.
export const queryGlobal = ({ points, camera, partial, signal, ...how }) =>
  post('/api/query/global', { points, camera, space: 'ground', k: 5, partial, ...how }, { signal });

export const queryLocal = ({ limb, points, camera, design, partial, signal, ...how }) =>
  post('/api/query/local', { limb, points, camera, design, k: 5, partial, ...how }, { signal });

export const queryOneStageLimb = ({ limb, points, camera, design, partial, signal, ...how }) =>
  post('/api/query/one-stage-limb', { limb, points, camera, design, k: 5, partial, ...how }, { signal });

export const compose = (choice) => post('/api/compose', choice);
export const exportGlb = (choice) => post('/api/export.glb', choice, { bytes: true });

// Sequences of clip segments (a long path): the best for a stroke, other segments for one of
// them, the best ways on from the end; each answers {sequences: [{segments, distance, polyline, ...}]}.
export const querySequence = ({ points, camera, partial, signal, ...how }) =>
  post('/api/query/sequence', { points, camera, k: 5, partial, ...how }, { signal });

// A limb's pieces over a sequence design (its whole length): sequences of {segments, limbs, limb,
// pieces, polyline, path, ...}; never partial.
export const queryLimbSequence = ({ limb, points, camera, design, signal, ...how }) =>
  post('/api/query/sequence', { points, camera, limb, design, k: 5, ...how, partial: false }, { signal });

export const querySegment = ({ segments, index, camera, words }) =>
  post('/api/query/segment', { segments, index, camera, k: 5, words });

export const queryExtend = ({ segments, points, camera, partial, signal, ...how }) =>
  post('/api/query/extend', { segments, points, camera, k: 5, partial, ...how }, { signal });

// A sequence design is {segments, limbs: {limb: [{window, at, frames}]}}.
export const composeSequence = (design) => post('/api/compose/sequence', design);
export const exportSequenceGlb = (design) => post('/api/export/sequence.glb', design, { bytes: true });

function fileForm(file) {
  const form = new FormData();
  form.append('file', file, file.name);
  return form;
}

export const uploadReference = (file) => post('/api/reference', fileForm(file));

export const listDesigns = () => get('/api/designs');
export const createDesign = (name, mode) => post(`/api/designs?mode=${mode}`, name ? { name } : {});
// Named by the person from now on (until then the server names it from its content).
export const renameDesign = (id, name) => request('PUT', `/api/designs/${id}/name`, { name });
export const getDesign = (id) => get(`/api/designs/${id}`);
export const addStep = (id, body) => post(`/api/designs/${id}/steps`, body);
// keepalive: a camera saved as the page closes still arrives.
export const putCamera = (id, body) => request('PUT', `/api/designs/${id}/camera`, body, { keepalive: true });
export const undo = (id) => post(`/api/designs/${id}/undo`);
export const redo = (id) => post(`/api/designs/${id}/redo`);
export const exportUrl = (id, format = 'bvh') => `/api/designs/${id}/export.${format}`;
// The design retargeted onto the skeleton of a BVH file of the user's: the raw response, to download.
export const exportOnto = (id, file) => fetch(exportUrl(id), { method: 'POST', body: fileForm(file) });
export const putReference = (id, file) => request('PUT', `/api/designs/${id}/reference`, fileForm(file));
export const getReference = (id) => get(`/api/designs/${id}/reference`);
export const deleteReference = (id) => request('DELETE', `/api/designs/${id}/reference`);
