// The replay page's script (src/export/replay.rs embeds it): reads the
// JSON data, draws a frame on both canvases, plays.
"use strict";
(function () {
  const state = document.getElementById("state");
  const errors = document.getElementById("errors");
  let errorCount = 0;
  function record(message) {
    errorCount += 1;
    errors.textContent += message + "\n";
    state.setAttribute("data-errors", String(errorCount));
  }
  window.addEventListener("error", function (e) { record("error: " + e.message); });
  window.addEventListener("unhandledrejection", function (e) { record("rejection: " + e.reason); });
  const consoleError = console.error.bind(console);
  console.error = function () {
    record("console.error: " + Array.prototype.join.call(arguments, " "));
    consoleError.apply(null, arguments);
  };

  const data = JSON.parse(document.getElementById("data").textContent);
  const frames = data.rows.length;
  const AXES = ["x", "y", "z"];
  const views = [
    { canvas: document.getElementById("front"), a: 1, b: 2 },
    { canvas: document.getElementById("side"), a: 0, b: 2 },
    { canvas: document.getElementById("top"), a: 0, b: 1 },
  ];
  // Room on the left and at the bottom for the axes' ticks and labels.
  const LEFT = 46, BOTTOM = 34, margin = 16;
  // Equal scales on both axes of a view, fitted to everything it shows.
  for (const v of views) {
    let lo = [Infinity, Infinity], hi = [-Infinity, -Infinity];
    const see = function (p) {
      lo[0] = Math.min(lo[0], p[v.a]); hi[0] = Math.max(hi[0], p[v.a]);
      lo[1] = Math.min(lo[1], p[v.b]); hi[1] = Math.max(hi[1], p[v.b]);
    };
    data.arm.forEach(function (f) { f.forEach(see); });
    data.tool.forEach(see);
    data.targets.forEach(see);
    data.scene_targets.forEach(see);
    data.cells.forEach(function (c) { c.corners.forEach(see); });
    const w = v.canvas.width - LEFT, h = v.canvas.height - BOTTOM;
    const span = Math.max(hi[0] - lo[0], hi[1] - lo[1], 1e-6);
    v.scale = Math.min((w - 2 * margin) / (hi[0] - lo[0] || span), (h - 2 * margin) / (hi[1] - lo[1] || span));
    v.x0 = LEFT + w / 2 - v.scale * (lo[0] + hi[0]) / 2;
    v.y0 = h / 2 + v.scale * (lo[1] + hi[1]) / 2;
    v.ctx = v.canvas.getContext("2d");
  }
  // A round tick step (1, 2 or 5 × 10^k metres) giving about 4–8 ticks.
  function tickStep(range) {
    const raw = range / 5, p = Math.pow(10, Math.floor(Math.log10(raw)));
    const m = raw / p;
    return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
  }
  // The view's axes: world coordinates in metres along the bottom and the
  // left edge, one scale for both (the views keep equal scales).
  function axes(v) {
    const c = v.ctx, W = v.canvas.width, H = v.canvas.height;
    const lo = [(LEFT - v.x0) / v.scale, (v.y0 - (H - BOTTOM)) / v.scale];
    const hi = [(W - v.x0) / v.scale, v.y0 / v.scale];
    const step = tickStep(Math.max(hi[0] - lo[0], hi[1] - lo[1]));
    const digits = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
    // A tick at zero reads 0.0, never -0.0.
    const label = function (t) { return (Math.abs(t) < step / 2 ? 0 : t).toFixed(digits); };
    c.strokeStyle = "#888"; c.fillStyle = "#555"; c.lineWidth = 1;
    c.font = "11px sans-serif";
    c.beginPath();
    c.moveTo(LEFT, 0); c.lineTo(LEFT, H - BOTTOM); c.lineTo(W, H - BOTTOM);
    c.stroke();
    c.textAlign = "center"; c.textBaseline = "top";
    for (let t = Math.ceil(lo[0] / step) * step; t <= hi[0]; t += step) {
      const x = v.x0 + v.scale * t;
      c.beginPath(); c.moveTo(x, H - BOTTOM); c.lineTo(x, H - BOTTOM + 4); c.stroke();
      c.fillText(label(t), x, H - BOTTOM + 5);
    }
    c.fillText(AXES[v.a] + " (m)", LEFT + (W - LEFT) / 2, H - 13);
    c.textAlign = "right"; c.textBaseline = "middle";
    for (let t = Math.ceil(lo[1] / step) * step; t <= hi[1]; t += step) {
      const y = v.y0 - v.scale * t;
      c.beginPath(); c.moveTo(LEFT - 4, y); c.lineTo(LEFT, y); c.stroke();
      c.fillText(label(t), LEFT - 6, y);
    }
    c.save();
    c.translate(10, (H - BOTTOM) / 2); c.rotate(-Math.PI / 2);
    c.textAlign = "center"; c.fillText(AXES[v.b] + " (m)", 0, 0);
    c.restore();
  }
  function px(v, p) { return [v.x0 + v.scale * p[v.a], v.y0 - v.scale * p[v.b]]; }
  function polyline(v, points, close) {
    const c = v.ctx;
    c.beginPath();
    points.forEach(function (p, i) {
      const q = px(v, p);
      if (i === 0) { c.moveTo(q[0], q[1]); } else { c.lineTo(q[0], q[1]); }
    });
    if (close) { c.closePath(); }
  }

  const slider = document.getElementById("slider");
  const clock = document.getElementById("clock");
  const values = document.getElementById("values");
  const play = document.getElementById("play");
  slider.max = String(frames - 1);
  let frame = 0;

  function draw(f) {
    frame = Math.max(0, Math.min(frames - 1, f));
    const row = data.rows[frame];
    const painted = [];
    data.cells.forEach(function (cell, i) {
      if (cell.painted_row !== null && cell.painted_row <= row) { painted.push(i); }
    });
    for (const v of views) {
      const c = v.ctx;
      c.clearRect(0, 0, v.canvas.width, v.canvas.height);
      axes(v);
      data.cells.forEach(function (cell, i) {
        polyline(v, cell.corners, true);
        if (painted.indexOf(i) >= 0) { c.fillStyle = "rgba(214,39,40,0.75)"; c.fill(); }
        c.strokeStyle = "#999"; c.lineWidth = 1; c.stroke();
      });
      // The scene's points (circle points, cell centres) as purple rings,
      // the reference's targets as green dots.
      c.strokeStyle = "#9467bd"; c.lineWidth = 1.5;
      data.scene_targets.forEach(function (p) {
        const q = px(v, p);
        c.beginPath(); c.arc(q[0], q[1], 3.5, 0, 2 * Math.PI); c.stroke();
      });
      c.fillStyle = "#2ca02c";
      data.targets.forEach(function (p) {
        const q = px(v, p);
        c.beginPath(); c.arc(q[0], q[1], 2.5, 0, 2 * Math.PI); c.fill();
      });
      polyline(v, data.tool.slice(0, frame + 1), false);
      c.strokeStyle = "#1f77b4"; c.lineWidth = 1.5; c.stroke();
      polyline(v, data.arm[frame], false);
      c.strokeStyle = "#222"; c.lineWidth = 4; c.lineJoin = "round"; c.stroke();
      c.fillStyle = "#222";
      data.arm[frame].forEach(function (p) {
        const q = px(v, p);
        c.beginPath(); c.arc(q[0], q[1], 3.5, 0, 2 * Math.PI); c.fill();
      });
      const hand = px(v, data.tool[frame]);
      c.fillStyle = "#ff7f0e";
      c.beginPath(); c.arc(hand[0], hand[1], 5, 0, 2 * Math.PI); c.fill();
    }
    const t = row / data.rate;
    slider.value = String(frame);
    clock.textContent = "t = " + t.toFixed(2) + " s of " + data.duration.toFixed(2) + " s";
    values.textContent = data.columns.map(function (name, i) {
      return name + " = " + data.features[frame][i].toFixed(2);
    }).join(", ");
    state.setAttribute("data-frame", String(frame));
    state.setAttribute("data-time", String(t));
    state.setAttribute("data-painted", painted.join(","));
  }
  function frameAt(t) { return Math.round(t * data.rate / data.step); }

  let playing = false, startWall = 0, startT = 0;
  function tick(now) {
    if (!playing) { return; }
    const t = startT + (now - startWall) / 1000;
    const f = frameAt(t);
    draw(f);
    if (f >= frames - 1) { setPlaying(false); return; }
    window.requestAnimationFrame(tick);
  }
  function setPlaying(on) {
    playing = on;
    play.textContent = on ? "pause" : "play";
    if (on) {
      if (frame >= frames - 1) { frame = 0; }
      startT = data.rows[frame] / data.rate;
      startWall = performance.now();
      window.requestAnimationFrame(tick);
    }
  }
  play.addEventListener("click", function () { setPlaying(!playing); });
  slider.addEventListener("input", function () { setPlaying(false); draw(Number(slider.value)); });

  // `#t=SECONDS` opens the page at that time, and changing it on an open
  // page moves there.
  function fromHash() {
    const hash = /t=([0-9.]+)/.exec(window.location.hash);
    if (hash) { setPlaying(false); draw(frameAt(Number(hash[1]))); }
    return hash !== null;
  }
  window.addEventListener("hashchange", fromHash);
  if (!fromHash()) { draw(0); setPlaying(true); }
})();
