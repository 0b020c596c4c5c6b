// An analysis: its progress (Server-Sent Events) until done; then the players, the phase
// timeline, the angle plot with a cursor that follows the video, and the faults' jumps.
"use strict";
(function () {
  const root = document.getElementById("analysis");
  const id = root.dataset.id;
  const PHASE_COLOURS = ["#4dabf7", "#69db7c", "#ffa94d", "#da77f2", "#ff8787", "#ffd43b",
                         "#38d9a9", "#a9e34b"];

  document.querySelectorAll("#delete").forEach((b) => b.addEventListener("click", async () => {
    if (!confirm("Delete this analysis, its video and everything made from it?")) return;
    await sl.api("DELETE", `/api/analyses/${id}`);
    location.href = "/";
  }));

  if (root.dataset.status !== "done") { progress(); return; }
  results();

  function progress() {
    const bar = document.getElementById("progress");
    const status = document.getElementById("status");
    const cancel = document.getElementById("cancel");
    if (cancel) cancel.addEventListener("click", async () => {
      cancel.disabled = true;
      try { await sl.api("POST", `/api/analyses/${id}/cancel`); } catch (e) { alert(e.message); }
    });
    const show = (s) => {
      bar.value = s.progress;
      status.textContent = s.status;
      status.className = "status " + s.status;
      document.getElementById("stage").textContent = s.stage || "";
      document.getElementById("percent").textContent = Math.round(s.progress * 100) + "%";
      sl.showError(document.getElementById("error"), s.error || "");
      if (cancel && !["queued", "running"].includes(s.status)) cancel.hidden = true;
    };
    const es = new EventSource(`/api/analyses/${id}/events`);
    es.addEventListener("progress", (e) => show(JSON.parse(e.data)));
    es.addEventListener("end", (e) => {
      const s = JSON.parse(e.data);
      show(s);
      es.close();
      if (s.status === "done") location.reload();
    });
    es.onerror = () => { /* the browser reconnects by itself */ };
  }

  async function results() {
    const series = await sl.api("GET", `/api/analyses/${id}/series`);
    const fps = series.fps || 30;
    const T = series.t_s.length;
    const sbs = document.getElementById("sbs");
    const obs = document.getElementById("obs");
    const ref = document.getElementById("ref");
    let master = sbs;  // the video the others and the cursor follow
    const followers = () => (master === sbs ? [] : [ref]);

    // views
    document.querySelectorAll(".tab").forEach((tab) => tab.addEventListener("click", () => {
      document.querySelectorAll(".tab").forEach((t) => t.classList.toggle("active", t === tab));
      const t = master.currentTime;
      master.pause();
      const sync = tab.dataset.view === "sync";
      document.getElementById("view-sbs").hidden = sync;
      document.getElementById("view-sync").hidden = !sync;
      master = sync ? (obs || ref) : sbs;
      master.currentTime = t;
      followers().forEach((v) => { if (v !== master) v.currentTime = t; });
      master.playbackRate = parseFloat(speed.value);
      draw();
    }));

    // transport
    const play = document.getElementById("play");
    const speed = document.getElementById("speed");
    const frameOf = (t) => Math.max(0, Math.min(T - 1, Math.round(t * fps)));
    const seekFrame = (f) => {
      const t = (Math.max(0, Math.min(T - 1, f)) + 0.5) / fps;  // the middle of the frame
      master.currentTime = t;
      followers().forEach((v) => { if (v !== master) v.currentTime = t; });
      draw();
    };
    play.addEventListener("click", () => {
      if (master.paused) {
        master.play();
        followers().forEach((v) => { if (v !== master) { v.playbackRate = master.playbackRate; v.play(); } });
      } else {
        master.pause();
        followers().forEach((v) => v.pause());
      }
    });
    document.getElementById("back").addEventListener("click", () => { master.pause(); seekFrame(frameOf(master.currentTime) - 1); });
    document.getElementById("fwd").addEventListener("click", () => { master.pause(); seekFrame(frameOf(master.currentTime) + 1); });
    speed.addEventListener("change", () => {
      [sbs, obs, ref].forEach((v) => { if (v) v.playbackRate = parseFloat(speed.value); });
    });
    document.addEventListener("keydown", (e) => {
      if (e.target.tagName === "SELECT" || e.target.tagName === "INPUT") return;
      if (e.key === "ArrowLeft") { master.pause(); seekFrame(frameOf(master.currentTime) - 1); e.preventDefault(); }
      if (e.key === "ArrowRight") { master.pause(); seekFrame(frameOf(master.currentTime) + 1); e.preventDefault(); }
      if (e.key === " ") { play.click(); e.preventDefault(); }
    });
    [sbs, obs, ref].forEach((v) => {
      if (!v) return;
      ["timeupdate", "seeked", "play", "pause"].forEach((ev) => v.addEventListener(ev, () => {
        if (v !== master) return;
        play.textContent = v.paused ? "▶" : "❚❚";
        followers().forEach((f) => {
          if (f !== master && Math.abs(f.currentTime - v.currentTime) > 1.5 / fps) f.currentTime = v.currentTime;
        });
        draw();
      }));
    });
    document.querySelectorAll("button.jump").forEach((b) => b.addEventListener("click", () => {
      master.pause();
      seekFrame(parseInt(b.dataset.frame, 10));
      document.querySelector(".player").scrollIntoView({behavior: "smooth", block: "start"});
    }));

    // phases
    const phases = [];
    series.phase.concat(series.r_phase || []).forEach((p) => { if (p && !phases.includes(p)) phases.push(p); });
    const colour = (p) => PHASE_COLOURS[phases.indexOf(p) % PHASE_COLOURS.length];
    document.getElementById("phase-legend").innerHTML = phases.map((p) =>
      `<span><i class="sw" style="background:${colour(p)}"></i>${p}</span>`).join("");

    // angles: the measurable ones first, the first fault's angle shown
    const info = JSON.parse(document.getElementById("angle-info").textContent || "{}");
    const select = document.getElementById("angle");
    const has = (a) => series.angles[a].obs.some((v) => v !== null);
    const names = Object.keys(series.angles).filter(has)
      .sort((a, b) => ((info[b] || {}).measurable ? 1 : 0) - ((info[a] || {}).measurable ? 1 : 0));
    names.forEach((a) => {
      const o = document.createElement("option");
      o.value = a;
      o.textContent = a.replace(/_/g, " ") + ((info[a] || {}).measurable ? "" : " (not measurable here)");
      select.appendChild(o);
    });
    const jump = document.querySelector("button.jump");
    if (jump && jump.dataset.joint && names.includes(jump.dataset.joint)) select.value = jump.dataset.joint;
    // angles are reported in their range (analysis.yaml); a turn past its end breaks the line
    const wrap = (a, v) => {
      if (v === null) return null;
      const lo = ((info[a] || {}).range_deg || [-180, 180])[0];
      return lo + ((((v - lo) % 360) + 360) % 360);
    };
    select.addEventListener("change", draw);

    const timeline = document.getElementById("timeline");
    const plot = document.getElementById("plot");
    const M = {l: 46, r: 12, t: 10, b: 24};
    const dpr = () => devicePixelRatio || 1;
    const xOf = (f, w) => M.l * dpr() + (w - (M.l + M.r) * dpr()) * (f / Math.max(1, T - 1));
    const fOfX = (x, w) => Math.round((x - M.l * dpr()) / (w - (M.l + M.r) * dpr()) * (T - 1));
    [timeline, plot].forEach((c) => c.addEventListener("click", (e) => {
      const r = c.getBoundingClientRect();
      master.pause();
      seekFrame(fOfX((e.clientX - r.left) * (c.width / r.width), c.width));
    }));

    function fit(c) {
      const r = c.getBoundingClientRect();
      const w = Math.round(r.width * devicePixelRatio);
      if (c.width !== w) { c.width = w; c.height = Math.round(parseFloat(c.getAttribute("height")) * devicePixelRatio); }
      const ctx = c.getContext("2d");
      return ctx;
    }
    plot.style.height = plot.getAttribute("height") + "px";
    timeline.style.height = timeline.getAttribute("height") + "px";

    function draw() {
      const f = frameOf(master.currentTime);
      document.getElementById("clock").textContent = `frame ${f} · ${master.currentTime.toFixed(2)} s`;
      const lp = series.phase[f], rp = (series.r_phase || [])[f];
      document.getElementById("phase-now").textContent =
        lp || rp ? `L: ${lp || "—"} · R: ${rp || "—"}` : "";
      plot.dataset.cursorFrame = String(f);
      // timeline
      let ctx = fit(timeline);
      const w = timeline.width, h = timeline.height;
      ctx.clearRect(0, 0, w, h);
      // two rows: the left arm's phases, the right arm's (each cut at its own events)
      const rowH = (h - 10) / 2;
      [series.phase, series.r_phase || series.phase].forEach((row, k) => {
        const y = 3 + k * (rowH + 4);
        ctx.fillStyle = "#66727f"; ctx.font = `${11 * dpr()}px system-ui, sans-serif`;
        ctx.fillText(k ? "R arm" : "L arm", 2 * dpr(), y + rowH * 0.75);
        for (let i = 0; i < T; i++) {
          const p = row[i];
          ctx.fillStyle = p ? colour(p) : "#e9ecef";
          const x0 = xOf(i - 0.5, w), x1 = xOf(i + 0.5, w);
          ctx.fillRect(x0, y, Math.max(1, x1 - x0 + 0.5), rowH);
        }
      });
      cursor(ctx, xOf(f, w), h);
      // plot
      ctx = fit(plot);
      const W = plot.width, H = plot.height, s = dpr();
      ctx.clearRect(0, 0, W, H);
      const raw = series.angles[select.value];
      if (!raw) return;
      const a = {obs: raw.obs.map((v) => wrap(select.value, v)), ref: raw.ref.map((v) => wrap(select.value, v))};
      const vals = a.obs.concat(a.ref).filter((v) => v !== null);
      let lo = Math.min(...vals), hi = Math.max(...vals);
      if (!(hi > lo)) { lo -= 10; hi += 10; }
      const pad = 0.08 * (hi - lo); lo -= pad; hi += pad;
      const yOf = (v) => M.t * s + (H - (M.t + M.b) * s) * (1 - (v - lo) / (hi - lo));
      const X = (i) => xOf(i, W);
      // phase bands: the phases of the arm this angle is judged in
      const shade = ((info[select.value] || {}).arm === "r" && series.r_phase) ? series.r_phase : series.phase;
      for (let i = 0; i < T; i++) {
        if (!shade[i]) continue;
        ctx.fillStyle = colour(shade[i]) + "22";
        ctx.fillRect(X(i - 0.5), M.t * s, X(i + 0.5) - X(i - 0.5) + 0.5, H - (M.t + M.b) * s);
      }
      // axes
      ctx.strokeStyle = "#ced4da"; ctx.fillStyle = "#66727f"; ctx.lineWidth = 1;
      ctx.font = `${12 * s}px system-ui, sans-serif`;
      const step = niceStep((hi - lo) / 5);
      for (let v = Math.ceil(lo / step) * step; v <= hi; v += step) {
        ctx.beginPath(); ctx.moveTo(M.l * s, yOf(v)); ctx.lineTo(W - M.r * s, yOf(v)); ctx.stroke();
        ctx.fillText(`${Math.round(v)}°`, 4 * s, yOf(v) + 4 * s);
      }
      const tStep = niceStep(series.t_s[T - 1] / 8 || 1);
      for (let t = 0; t <= series.t_s[T - 1]; t += tStep) {
        ctx.fillText(`${t.toFixed(tStep < 1 ? 1 : 0)} s`, X(t * fps) - 10 * s, H - 6 * s);
      }
      line(ctx, a.ref, X, yOf, "#1971c2", 2 * s);
      line(ctx, a.obs, X, yOf, "#e8590c", 2 * s);
      cursor(ctx, X(f), H);
    }
    function line(ctx, ys, X, Y, colour, width) {
      ctx.strokeStyle = colour; ctx.lineWidth = width; ctx.beginPath();
      let pen = false;
      ys.forEach((v, i) => {
        if (v === null || (i > 0 && ys[i - 1] !== null && Math.abs(v - ys[i - 1]) > 180)) {
          pen = false;
          if (v === null) return;
        }
        if (pen) ctx.lineTo(X(i), Y(v)); else ctx.moveTo(X(i), Y(v));
        pen = true;
      });
      ctx.stroke();
    }
    function cursor(ctx, x, h) {
      ctx.strokeStyle = "#17212b"; ctx.lineWidth = 2 * devicePixelRatio;
      ctx.beginPath(); ctx.moveTo(x, 0); ctx.lineTo(x, h); ctx.stroke();
    }
    function niceStep(raw) {
      const p = Math.pow(10, Math.floor(Math.log10(raw)));
      const m = raw / p;
      return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
    }
    window.addEventListener("resize", draw);
    // open at the first complete cycle: the first frame both sides are compared
    const start = parseInt(document.querySelector(".player").dataset.startFrame || "0", 10);
    if (start > 0) {
      const go = () => seekFrame(start);
      if (master.readyState >= 1) go(); else master.addEventListener("loadedmetadata", go, {once: true});
    }
    // a playing video moves the cursor smoothly, between timeupdate events
    (function tick() { if (!master.paused) draw(); requestAnimationFrame(tick); })();
    draw();
  }
})();
