// hillclimb replay page: decode the trace's arrays, draw the trajectory, the time plots and the
// transition log, and keep robot, chart highlight, readouts and cursor in step with the timeline.
// No library, no network: everything this needs is inlined in the page (issue 13).
(function () {
  "use strict";
  const D = JSON.parse(document.getElementById("hc-data").textContent);
  const N = D.n, dt = D.dt;
  const $ = (id) => document.getElementById(id);
  const SVGNS = "http://www.w3.org/2000/svg";
  const TYPES = { Int32Array, Int16Array, Uint16Array, Float32Array };
  const COLOURS = { search: "#1f77b4", climb: "#ff7f0e", descent: "#2ca02c", paused: "#9e9e9e", done: "#9467bd" };
  const A = {};             // decoded per-tick arrays
  let cur = 0;              // current tick (float while playing)
  let playing = false, last = 0;
  let shownState = -1, shownFired = -2;

  function decodeBase64(text) {
    const raw = atob(text), out = new Uint8Array(raw.length);
    for (let i = 0; i < raw.length; i++) out[i] = raw.charCodeAt(i);
    return out;
  }

  async function inflate(spec) {
    // zlib data inflated by the browser's own DecompressionStream (works from file://)
    const stream = new Blob([decodeBase64(spec.data)]).stream().pipeThrough(new DecompressionStream("deflate"));
    const arr = new TYPES[spec.type](await new Response(stream).arrayBuffer());
    if (spec.delta !== "1") return arr;
    const scale = parseFloat(spec.scale), out = new Float64Array(arr.length);
    let acc = 0;
    for (let i = 0; i < arr.length; i++) { acc += arr[i]; out[i] = acc / scale; }
    return out;
  }

  // index of the last element of sorted `arr` that is <= v (-1 if none)
  function lastAtOrBefore(arr, v) {
    let lo = 0, hi = arr.length - 1, ans = -1;
    while (lo <= hi) {
      const mid = (lo + hi) >> 1;
      if (arr[mid] <= v) { ans = mid; lo = mid + 1; } else hi = mid - 1;
    }
    return ans;
  }

  const bit = (name) => D.bits.indexOf(name);
  const fmtTime = (k) => (D.t0 + k * dt).toFixed(2) + " s";

  function stateAt(k) {
    const i = lastAtOrBefore(D.timeline.state_start, k);
    return i < 0 ? "" : D.stateLabels[D.timeline.state_index[i]];
  }

  function firedAt(k) {
    const j = lastAtOrBefore(D.timeline.fired_tick, k);
    return j;
  }

  // ---- world: trajectory by phase, events, robot ----------------------------------------------
  function drawWorld() {
    const paths = $("hc-paths");
    for (const p of D.paths) {
      const el = document.createElementNS(SVGNS, "path");
      el.setAttribute("d", p.d);
      el.setAttribute("class", "traj " + p.phase);
      const title = document.createElementNS(SVGNS, "title");
      title.textContent = p.phase + ": " + fmtTime(p.start) + " – " + fmtTime(p.end);
      el.appendChild(title);
      paths.appendChild(el);
    }
    const evs = $("hc-events");
    for (const e of D.events) {
      let el;
      if (e.kind === "bump" || e.kind === "pause") {
        el = document.createElementNS(SVGNS, "circle");
        el.setAttribute("cx", e.x); el.setAttribute("cy", e.y); el.setAttribute("r", e.kind === "pause" ? "0.09" : "0.045");
      } else {
        const r = 0.045, pts = e.kind === "cliff"
          ? [[e.x, e.y + r], [e.x + r, e.y], [e.x, e.y - r], [e.x - r, e.y]]
          : [[e.x - r, e.y - r], [e.x + r, e.y - r], [e.x + r, e.y + r], [e.x - r, e.y + r]];
        el = document.createElementNS(SVGNS, "polygon");
        el.setAttribute("points", pts.map((p) => p.join(",")).join(" "));
      }
      el.setAttribute("class", "ev " + e.kind);
      const title = document.createElementNS(SVGNS, "title");
      title.textContent = e.kind + " (" + e.what + ") at " + fmtTime(e.tick);
      el.appendChild(title);
      el.addEventListener("click", () => seek(e.tick));
      evs.appendChild(el);
    }
  }

  // ---- chart highlighting -----------------------------------------------------------------------
  function chartElement(id) { return id ? document.getElementById(id) : null; }

  // mouse wheel zooms the chart about the pointer, dragging pans, a double click shows it whole
  function chartNavigation() {
    const svg = document.querySelector("#hc-chart-wrap svg");
    if (!svg) return;
    const box = () => svg.getAttribute("viewBox").split(/[\s,]+/).map(Number);
    const toChart = (ev) => new DOMPoint(ev.clientX, ev.clientY).matrixTransform(svg.getScreenCTM().inverse());
    svg.addEventListener("wheel", (ev) => {
      ev.preventDefault();
      const [x, y, w, h] = box(), p = toChart(ev), f = ev.deltaY > 0 ? 1.15 : 1 / 1.15;
      svg.setAttribute("viewBox", [p.x - (p.x - x) * f, p.y - (p.y - y) * f, w * f, h * f].join(" "));
    }, { passive: false });
    let drag = null;
    svg.addEventListener("mousedown", (ev) => { drag = toChart(ev); ev.preventDefault(); });
    window.addEventListener("mouseup", () => { drag = null; });
    svg.addEventListener("mousemove", (ev) => {
      if (!drag) return;
      const [x, y, w, h] = box(), p = toChart(ev);
      svg.setAttribute("viewBox", [x - (p.x - drag.x), y - (p.y - drag.y), w, h].join(" "));
    });
    svg.addEventListener("dblclick", () => { if (fullViewBox) svg.setAttribute("viewBox", fullViewBox); });
  }

  function initChart() {
    if (!D.chart) return;
    fullViewBox = document.querySelector("#hc-chart-wrap svg").getAttribute("viewBox");
    chartNavigation();
    for (const [name, id] of Object.entries(D.chart.states)) {
      const el = chartElement(id);
      if (el) el.setAttribute("data-state", name);
    }
  }

  // "zoom to the active machine": the chart's viewBox follows the innermost composite state around
  // the active leaf (the whole chart when the box is unchecked)
  let fullViewBox = null, zoomedTo = null;
  function zoomChart(label) {
    const svg = document.querySelector("#hc-chart-wrap svg"), box = $("hc-zoom");
    if (!svg) return;
    const leaf = label.split("+").filter(Boolean)[0];
    const el = box && box.checked && leaf ? chartElement((D.chart.parents[leaf] || [])[0]) : null;
    if (el === zoomedTo) return;
    zoomedTo = el;
    if (!el) { svg.setAttribute("viewBox", fullViewBox); return; }
    const b = el.getBBox(), t = svg.getCTM().inverse().multiply(el.getCTM());
    const p = new DOMPoint(b.x, b.y).matrixTransform(t);
    const q = new DOMPoint(b.x + b.width, b.y + b.height).matrixTransform(t);
    const pad = 12;
    svg.setAttribute("viewBox", [Math.min(p.x, q.x) - pad, Math.min(p.y, q.y) - pad,
      Math.abs(q.x - p.x) + 2 * pad, Math.abs(q.y - p.y) + 2 * pad].map((v) => v.toFixed(1)).join(" "));
  }

  function highlight(stateIndex, firedIndex) {
    if (!D.chart) return;
    document.querySelectorAll(".hc-active, .hc-active-parent, .hc-fired, .hc-fired-internal")
      .forEach((el) => el.classList.remove("hc-active", "hc-active-parent", "hc-fired", "hc-fired-internal"));
    const label = D.stateLabels[stateIndex] || "";
    zoomChart(label);
    for (const leaf of label.split("+").filter(Boolean)) {
      const el = chartElement(D.chart.states[leaf]);
      if (el) el.classList.add("hc-active");
      for (const pid of D.chart.parents[leaf] || []) {
        const p = chartElement(pid);
        if (p) p.classList.add("hc-active-parent");
      }
    }
    if (firedIndex >= 0) {
      const fired = D.firedLabels[D.timeline.fired_index[firedIndex]] || "";
      for (const one of fired.split(";").filter(Boolean)) {
        const edges = D.chart.transitions[one];
        if (edges) {
          for (const id of edges) { const el = chartElement(id); if (el) el.classList.add("hc-fired"); }
        } else if (one.endsWith("->")) {  // internal transition: listed in its state's box
          const el = chartElement(D.chart.states[one.slice(0, -2)]);
          if (el) el.classList.add("hc-fired-internal");
        }
      }
    }
  }

  // ---- time plots: min/max envelope per pixel column (drawing decimated, data exact) -----------
  const PLOT_H = 54, LANE_H = 9;
  let plots = [];

  function envelope(ctx, values, W, y, colour) {
    ctx.fillStyle = colour;
    let prev = values[0];
    for (let c = 0; c < W; c++) {
      const i0 = Math.floor(c * N / W), i1 = Math.max(i0 + 1, Math.floor((c + 1) * N / W));
      let lo = prev, hi = prev;
      for (let i = i0; i < i1 && i < N; i++) { const v = values[i]; if (v < lo) lo = v; if (v > hi) hi = v; }
      prev = values[Math.min(i1, N) - 1];
      const a = y(hi), b = y(lo);
      ctx.fillRect(c, a, 1, Math.max(1, b - a));
    }
  }

  function lanes(ctx, W, H, names, bitsArr) {
    const masks = names.map((n) => 1 << bit(n[0]));
    names.forEach((n, j) => {
      const top = 14 + j * LANE_H;
      ctx.fillStyle = "#f3f3f3"; ctx.fillRect(0, top, W, LANE_H - 2);
      ctx.fillStyle = n[1];
      for (let c = 0; c < W; c++) {
        const i0 = Math.floor(c * N / W), i1 = Math.max(i0 + 1, Math.floor((c + 1) * N / W));
        for (let i = i0; i < i1 && i < N; i++) { if (bitsArr[i] & masks[j]) { ctx.fillRect(c, top, 1, LANE_H - 2); break; } }
      }
      ctx.fillStyle = "#555"; ctx.font = "9px Helvetica, Arial, sans-serif";
      ctx.fillText(n[2], W - 70, top + LANE_H - 2);
    });
  }

  function label(ctx, text) {
    ctx.font = "10px Helvetica, Arial, sans-serif";
    const w = ctx.measureText(text).width;
    ctx.fillStyle = "rgba(255,255,255,0.85)"; ctx.fillRect(2, 1, w + 6, 12);
    ctx.fillStyle = "#333"; ctx.fillText(text, 5, 10);
  }

  function maxOf(arr) { let m = -Infinity; for (let i = 0; i < arr.length; i++) if (arr[i] > m) m = arr[i]; return m; }
  function minOf(arr) { let m = Infinity; for (let i = 0; i < arr.length; i++) if (arr[i] < m) m = arr[i]; return m; }

  function definePlots() {
    const tiltTop = Math.max(2.2 * D.hill, Math.min(0.12, maxOf(A.tilt) * 1.05));
    const wallTop = Math.max(1.3 * D.wallThreshold, maxOf(A.wallSignal) * 1.05);
    const wheelAbs = Math.max(50, Math.max(maxOf(A.left), maxOf(A.right), -minOf(A.left), -minOf(A.right)) * 1.1);
    plots = [
      { name: "tilt ax²+ay² (g²), hill at ≥ " + D.hill, h: PLOT_H, draw(ctx, W, H) {
        const y = (v) => H - 2 - (Math.min(v, tiltTop) / tiltTop) * (H - 16);
        envelope(ctx, A.tilt, W, y, "#00897b");
        threshold(ctx, W, y(D.hill));
      } },
      { name: "wallSignal (0–4095), obstacle at ≥ " + D.wallThreshold, h: PLOT_H, draw(ctx, W, H) {
        const y = (v) => H - 2 - (v / wallTop) * (H - 16);
        envelope(ctx, A.wallSignal, W, y, "#5e35b1");
        threshold(ctx, W, y(D.wallThreshold));
      } },
      { name: "bumpers, cliff sensors, wheel drops", h: 14 + 9 * LANE_H, draw(ctx, W, H) {
        lanes(ctx, W, H, [["bumpLeft", "#e53935", "bump left"], ["bumpRight", "#c62828", "bump right"],
          ["cliffLeft", "#6a1b9a", "cliff left"], ["cliffFrontLeft", "#8e24aa", "cliff front-left"],
          ["cliffFrontRight", "#8e24aa", "cliff front-right"], ["cliffRight", "#6a1b9a", "cliff right"],
          ["wheeldropLeft", "#ffb300", "drop left"], ["wheeldropRight", "#ffb300", "drop right"],
          ["wheeldropCaster", "#ff8f00", "drop caster"]], A.bits);
      } },
      { name: "wheel speeds (mm/s): left blue, right red", h: PLOT_H, draw(ctx, W, H) {
        const y = (v) => 14 + (H - 16) * (0.5 - 0.5 * v / wheelAbs);
        ctx.fillStyle = "#ddd"; ctx.fillRect(0, y(0), W, 1);
        envelope(ctx, A.left, W, y, "rgba(30,136,229,0.8)");
        envelope(ctx, A.right, W, y, "rgba(229,57,53,0.6)");
      } },
      { name: "phase and transitions (every transition is a tick)", h: 48, draw(ctx, W, H) {
        const tl = D.timeline, px = (k) => k * W / N;
        for (let i = 0; i < tl.phase_start.length; i++) {
          const a = px(tl.phase_start[i]), b = i + 1 < tl.phase_start.length ? px(tl.phase_start[i + 1]) : W;
          ctx.fillStyle = COLOURS[D.phases[tl.phase_index[i]]];
          ctx.fillRect(Math.floor(a), 14, Math.max(1, Math.ceil(b - a)), 10);
        }
        ctx.fillStyle = "#333";
        for (const k of tl.fired_tick) ctx.fillRect(Math.floor(px(k)), 25, 1, 6);
        ctx.font = "9px Helvetica, Arial, sans-serif"; ctx.fillStyle = "#555";
        const total = N * dt, step = niceStep(total / 8);
        for (let t = 0; t <= total; t += step) {
          const x = Math.floor(t / dt * W / N);
          ctx.fillRect(x, 32, 1, 4);
          ctx.fillText(t.toFixed(0) + " s", Math.max(0, Math.min(x - 8, W - 34)), H - 2);
        }
      } },
    ];
  }

  function niceStep(raw) {
    const p = Math.pow(10, Math.floor(Math.log10(Math.max(raw, 1e-9))));
    for (const m of [1, 2, 5, 10]) if (m * p >= raw) return m * p;
    return 10 * p;
  }

  function threshold(ctx, W, y) {
    ctx.fillStyle = "#d81b60";
    for (let x = 0; x < W; x += 6) ctx.fillRect(x, Math.round(y), 3, 1);
  }

  function layoutPlots() {
    const host = $("hc-plots");
    host.querySelectorAll("canvas").forEach((c) => c.remove());
    const W = Math.max(200, host.clientWidth);
    for (const p of plots) {
      const canvas = document.createElement("canvas");
      canvas.width = W; canvas.height = p.h;
      canvas.style.height = p.h + "px";
      canvas.title = p.name;
      host.appendChild(canvas);
      const ctx = canvas.getContext("2d");
      if (N > 0) p.draw(ctx, W, p.h);
      label(ctx, p.name);
    }
    placeCursor();
  }

  function placeCursor() {
    const host = $("hc-plots");
    const W = host.clientWidth;
    $("hc-cursor").style.left = (N > 0 ? (Math.floor(cur) + 0.5) * W / N : 0) + "px";
  }

  // ---- transition log ---------------------------------------------------------------------------
  function buildLog() {
    const ol = $("hc-log"), tl = D.timeline, frag = document.createDocumentFragment();
    for (let j = 0; j < tl.fired_tick.length; j++) {
      const li = document.createElement("li");
      li.textContent = fmtTime(tl.fired_tick[j]).padStart(10) + "  " + D.firedLabels[tl.fired_index[j]];
      li.dataset.tick = tl.fired_tick[j];
      frag.appendChild(li);
    }
    ol.appendChild(frag);
    ol.addEventListener("click", (ev) => { const li = ev.target.closest("li"); if (li) seek(+li.dataset.tick); });
    $("hc-log-count").textContent = tl.fired_tick.length;
  }

  function markLog(j, previous) {
    const ol = $("hc-log");
    if (previous >= 0 && ol.children[previous]) ol.children[previous].classList.remove("current");
    const li = j >= 0 ? ol.children[j] : null;
    if (li) {
      li.classList.add("current");
      const top = li.offsetTop - ol.offsetTop;
      if (top < ol.scrollTop || top > ol.scrollTop + ol.clientHeight - 14) ol.scrollTop = top - ol.clientHeight / 2;
    }
  }

  // ---- the current time -------------------------------------------------------------------------
  function show() {
    const k = Math.max(0, Math.min(N - 1, Math.floor(cur)));
    const x = A.x[k], y = A.y[k], h = A.heading[k] * 180 / Math.PI;
    const robot = $("hc-robot");
    robot.setAttribute("transform", "translate(" + x.toFixed(4) + " " + y.toFixed(4) + ") rotate(" + h.toFixed(2) + ")");
    robot.dataset.x = x.toFixed(4); robot.dataset.y = y.toFixed(4);
    $("hc-time").textContent = fmtTime(k) + " / " + fmtTime(N - 1) + "  (tick " + k + ")";
    $("hc-scrub").value = k;
    const si = lastAtOrBefore(D.timeline.state_start, k);
    const stateIndex = si < 0 ? -1 : D.timeline.state_index[si];
    const fj = firedAt(k);
    if (stateIndex !== shownState || fj !== shownFired) {
      highlight(stateIndex, fj);
      $("hc-state").textContent = D.stateLabels[stateIndex] || "";
      $("hc-fired").textContent = fj < 0 ? "—"
        : D.firedLabels[D.timeline.fired_index[fj]] + " at " + fmtTime(D.timeline.fired_tick[fj]);
      markLog(fj, shownFired);
      shownState = stateIndex; shownFired = fj;
    }
    const b = A.bits[k], on = (n) => (b >> bit(n)) & 1;
    $("hc-readout").textContent =
      "x " + x.toFixed(3) + " m  y " + y.toFixed(3) + " m  z " + A.z[k].toFixed(3) + " m  heading " +
      (((h % 360) + 540) % 360 - 180).toFixed(1) + "°  |  tilt " + A.tilt[k].toFixed(4) + "  wallSignal " +
      A.wallSignal[k] + "  bump " + on("bumpLeft") + on("bumpRight") + "  cliff " + on("cliffLeft") +
      on("cliffFrontLeft") + on("cliffFrontRight") + on("cliffRight") + "  drop " + on("wheeldropLeft") +
      on("wheeldropRight") + on("wheeldropCaster") + "  |  wheels L " + A.left[k] + " R " + A.right[k] + " mm/s";
    placeCursor();
  }

  function seek(k) { cur = Math.max(0, Math.min(N - 1, k)); show(); }

  function setPlaying(on) {
    playing = on && N > 1;
    $("hc-play").textContent = playing ? "❚❚ pause" : "▶ play";
    if (playing) {
      if (cur >= N - 1) cur = 0;
      last = performance.now();
      requestAnimationFrame(frame);
    }
  }

  function frame(now) {
    if (!playing) return;
    const speed = parseFloat($("hc-speed").value);
    cur += (now - last) / 1000 * speed / dt;
    last = now;
    if (cur >= N - 1) { cur = N - 1; show(); setPlaying(false); return; }
    show();
    requestAnimationFrame(frame);
  }

  function plotSeek(ev) {
    const host = $("hc-plots"), r = host.getBoundingClientRect();
    seek(Math.floor((ev.clientX - r.left) / r.width * N));
  }

  async function main() {
    if (typeof DecompressionStream === "undefined") {
      $("hc-title").textContent += " — this browser lacks DecompressionStream; use a current Chrome, Firefox or Safari";
      return;
    }
    const names = Object.keys(D.arrays);
    const decoded = await Promise.all(names.map((n) => inflate(D.arrays[n])));
    names.forEach((n, i) => { A[n] = decoded[i]; });
    $("hc-scrub").max = Math.max(0, N - 1);
    drawWorld();
    initChart();
    buildLog();
    definePlots();
    layoutPlots();
    if ($("hc-zoom")) $("hc-zoom").addEventListener("change", () => { shownState = -1; show(); });
    $("hc-play").addEventListener("click", () => setPlaying(!playing));
    $("hc-scrub").addEventListener("input", (ev) => { setPlaying(false); seek(+ev.target.value); });
    let dragging = false;
    const plotsHost = $("hc-plots");
    plotsHost.addEventListener("mousedown", (ev) => { dragging = true; setPlaying(false); plotSeek(ev); });
    window.addEventListener("mousemove", (ev) => { if (dragging) plotSeek(ev); });
    window.addEventListener("mouseup", () => { dragging = false; });
    window.addEventListener("resize", layoutPlots);
    document.addEventListener("keydown", (ev) => {
      if (ev.code === "Space" && ev.target.tagName !== "SELECT" && ev.target.tagName !== "BUTTON") {
        ev.preventDefault(); setPlaying(!playing);
      }
    });
    seek(0);
    window.hcReplay = { seek, tick: () => Math.floor(cur), state: (k) => stateAt(k === undefined ? Math.floor(cur) : k),
                        playing: () => playing, n: N };
    document.body.dataset.ready = "1";
  }

  main().catch((err) => { $("hc-title").textContent += " — replay failed: " + err; throw err; });
})();
