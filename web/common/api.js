// Small JSON helpers shared by the mvtrack web apps.

// fetch() that sends/receives JSON and throws an Error carrying the server's message
// ({"error": "..."}) and status for any non-2xx answer. Same-origin only: the access cookie
// (set when the page was opened through the URL mvtrack printed) goes along by itself, and
// the browser adds the Origin header that the server wants on POST/PUT.
export async function fetchJson(url, { method = 'GET', body } = {}) {
  const init = { method, headers: {} };
  if (body !== undefined) {
    init.headers['Content-Type'] = 'application/json';
    init.body = JSON.stringify(body);
  }
  const response = await fetch(url, init);
  const text = await response.text();
  let data = null;
  try { data = text ? JSON.parse(text) : null; } catch { data = { error: text }; }
  if (!response.ok) {
    const error = new Error((data && data.error) || `${response.status} ${response.statusText}`);
    error.status = response.status;
    throw error;
  }
  return data;
}

// Loads an image element and resolves once it is decoded.
export function loadImage(url) {
  return new Promise((resolve, reject) => {
    const image = new Image();
    image.onload = () => resolve(image);
    image.onerror = () => reject(new Error(`cannot load ${url}`));
    image.src = url;
  });
}
