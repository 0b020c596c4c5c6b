// Shared helpers of the strokelab pages (no framework, no build step).
"use strict";
const sl = {
  async api(method, url, body) {
    const opts = {method, headers: {}};
    if (body instanceof FormData) opts.body = body;
    else if (body !== undefined) {
      opts.body = JSON.stringify(body);
      opts.headers["Content-Type"] = "application/json";
    }
    const r = await fetch(url, opts);
    const text = await r.text();
    let data = null;
    try { data = text ? JSON.parse(text) : null; } catch (e) { data = {detail: text}; }
    if (!r.ok) throw new Error((data && data.detail) || `${r.status} ${r.statusText}`);
    return data;
  },
  when(t) {
    const d = new Date(t * 1000);
    return d.toLocaleDateString(undefined, {day: "numeric", month: "short", year: "numeric"}) +
      " " + d.toLocaleTimeString(undefined, {hour: "2-digit", minute: "2-digit"});
  },
  showError(el, message) {
    el.textContent = message;
    el.hidden = !message;
  },
};
document.querySelectorAll(".when[data-t]").forEach((el) => {
  el.textContent = sl.when(parseFloat(el.dataset.t));
});
document.querySelectorAll("select option").forEach((o) => {
  // "name · 1734270000" -> "name · 15 Dec 2026 13:40"
  o.textContent = o.textContent.replace(/\b(1[6-9]\d{8})\b/, (m) => sl.when(parseInt(m, 10)));
});
