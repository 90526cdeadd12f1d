// The ekonte preview player: draws the stick figures of /animation.json on a
// canvas with a small orbiting perspective camera, plays, scrubs, shows the
// dialogue, and reloads the page when /events announces a new build. The
// orbit, the zoom, the time and whether it plays are kept across reloads in
// sessionStorage (this tab only).
"use strict";
(function () {
  const STATE_KEY = "ekonte-preview-view";
  // Saves the player's state; set once the animation is shown.
  let save = null;
  const generation = Number(document.body.dataset.generation);
  const events = new EventSource("/events");
  events.addEventListener("update", function (e) {
    if (Number(e.data) !== generation) {
      if (save) save();
      location.reload();
    }
  });
  window.addEventListener("pagehide", function () { if (save) save(); });

  const canvas = document.getElementById("view");
  if (!canvas) return;
  const ctx = canvas.getContext("2d");
  const scrub = document.getElementById("scrub");
  const play = document.getElementById("play");
  const clock = document.getElementById("clock");
  const subtitle = document.getElementById("subtitle");
  const markers = document.getElementById("markers");
  const colors = ["#e74c3c", "#5dade2", "#58d68d", "#af7ac5", "#f5b041", "#48c9b0"];

  let data = null;
  let frame = 0;
  let playing = true;
  let last = null;
  let clockTime = 0;
  const view = { yaw: 0.5, pitch: 0.35, distance: 8, center: [0, 1, 0] };
  // Whether the user moved the camera: until then, each build is framed anew.
  let moved = false;

  // The state saved by the page before this one, or null.
  function saved() {
    try {
      const s = JSON.parse(sessionStorage.getItem(STATE_KEY));
      return s && typeof s === "object" ? s : null;
    } catch (e) {
      return null; // storage disabled, or not ours
    }
  }

  function finite(x) { return typeof x === "number" && isFinite(x); }

  // Takes the camera, time and play state of `s` where they make sense.
  function restore(s) {
    if (s.moved && finite(s.yaw) && finite(s.pitch) && finite(s.distance) &&
        Array.isArray(s.center) && s.center.length === 3 && s.center.every(finite)) {
      view.yaw = s.yaw;
      view.pitch = Math.max(-1.4, Math.min(1.4, s.pitch));
      view.distance = Math.max(1, s.distance);
      view.center = s.center.slice();
      moved = true;
    }
    if (finite(s.time) && s.time >= 0) {
      frame = Math.min(Math.floor(s.time * data.fps + 1e-6), Math.max(0, data.frames - 1));
    }
    if (typeof s.playing === "boolean") playing = s.playing;
    play.textContent = playing ? "Pause" : "Play";
    clockTime = frame / data.fps;
  }

  function store() {
    try {
      sessionStorage.setItem(STATE_KEY, JSON.stringify({
        yaw: view.yaw, pitch: view.pitch, distance: view.distance, center: view.center,
        moved: moved, time: frame / data.fps, playing: playing,
      }));
    } catch (e) {
      // Storage disabled or full: the next page starts afresh.
    }
  }

  fetch("/animation.json", { cache: "no-store" })
    .then(function (r) { if (!r.ok) throw new Error(r.status); return r.json(); })
    .then(start)
    .catch(function (e) { canvas.dataset.error = String(e); });

  function start(d) {
    data = d;
    scrub.max = String(Math.max(0, d.frames - 1));
    frame0Fit();
    const s = saved();
    if (s) restore(s);
    save = store;
    for (const p of d.panels) {
      const m = document.createElement("div");
      m.className = "marker";
      m.style.left = (100 * p.start_frame / Math.max(1, d.frames - 1)) + "%";
      m.textContent = p.name || "";
      m.title = (p.name || "panel") + " at " + p.start.toFixed(2) + " s";
      markers.appendChild(m);
    }
    draw();
    requestAnimationFrame(tick);
  }

  // Centre the orbit on the cast and back off far enough to see everyone.
  function frame0Fit() {
    let lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    for (const c of data.characters) {
      for (const f of c.positions) {
        for (let i = 0; i + 2 < f.length; i += 3) {
          for (let k = 0; k < 3; k++) {
            lo[k] = Math.min(lo[k], f[i + k]);
            hi[k] = Math.max(hi[k], f[i + k]);
          }
        }
      }
    }
    if (!isFinite(lo[0])) return;
    view.center = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2];
    const size = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 2);
    view.distance = size * 1.8 + 2;
  }

  function project(p) {
    const cy = Math.cos(view.yaw), sy = Math.sin(view.yaw);
    const cp = Math.cos(view.pitch), sp = Math.sin(view.pitch);
    const x = p[0] - view.center[0], y = p[1] - view.center[1], z = p[2] - view.center[2];
    // Rotate the world about Y by -yaw, then about X by pitch.
    const x1 = cy * x - sy * z, z1 = sy * x + cy * z;
    const y2 = cp * y - sp * z1, z2 = sp * y + cp * z1;
    const depth = view.distance - z2;
    if (depth < 0.05) return null;
    const f = canvas.height / (2 * Math.tan(Math.PI / 8));
    return [canvas.width / 2 + f * x1 / depth, canvas.height / 2 - f * y2 / depth];
  }

  function line(a, b) {
    const pa = project(a), pb = project(b);
    if (!pa || !pb) return;
    ctx.beginPath();
    ctx.moveTo(pa[0], pa[1]);
    ctx.lineTo(pb[0], pb[1]);
    ctx.stroke();
  }

  function draw() {
    ctx.fillStyle = "#1e1f26";
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    ctx.lineWidth = 1;
    ctx.strokeStyle = "#3a3c48";
    const cx = Math.round(view.center[0]), cz = Math.round(view.center[2]);
    for (let i = -6; i <= 6; i++) {
      line([cx + i, 0, cz - 6], [cx + i, 0, cz + 6]);
      line([cx - 6, 0, cz + i], [cx + 6, 0, cz + i]);
    }
    ctx.lineWidth = 3;
    ctx.lineCap = "round";
    data.characters.forEach(function (c, n) {
      const f = c.positions[Math.min(frame, c.positions.length - 1)];
      if (!f) return;
      const at = function (j) { return [f[3 * j], f[3 * j + 1], f[3 * j + 2]]; };
      ctx.strokeStyle = colors[n % colors.length];
      for (const [p, j] of c.bones) line(at(p), at(j));
    });
    const t = frame / data.fps;
    clock.textContent = t.toFixed(2) + " s";
    scrub.value = String(frame);
    canvas.dataset.view = [view.yaw, view.pitch, view.distance].map(function (x) { return x.toFixed(4); }).join(" ");
    const cue = data.dialogue.find(function (d) { return d.start <= t && t < d.end; });
    subtitle.textContent = cue ? cue.speaker + ": " + cue.text : "";
    canvas.dataset.frame = String(frame);
  }

  function tick(now) {
    if (playing && data.frames > 1) {
      if (last !== null) clockTime += (now - last) / 1000;
      frame = Math.floor(clockTime * data.fps) % data.frames;
      draw();
    }
    last = now;
    requestAnimationFrame(tick);
  }

  function setPlaying(on) {
    playing = on;
    play.textContent = on ? "Pause" : "Play";
    clockTime = frame / data.fps;
  }

  play.addEventListener("click", function () { if (data) setPlaying(!playing); });
  document.addEventListener("keydown", function (e) {
    if (e.key === " " && data && e.target === document.body) { e.preventDefault(); setPlaying(!playing); }
  });
  scrub.addEventListener("input", function () {
    if (!data) return;
    frame = Number(scrub.value);
    setPlaying(false);
    draw();
  });

  let drag = null;
  canvas.addEventListener("pointerdown", function (e) {
    drag = [e.clientX, e.clientY];
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener("pointermove", function (e) {
    if (!drag || !data) return;
    view.yaw -= (e.clientX - drag[0]) * 0.01;
    view.pitch = Math.max(-1.4, Math.min(1.4, view.pitch + (e.clientY - drag[1]) * 0.01));
    moved = true;
    drag = [e.clientX, e.clientY];
    draw();
  });
  canvas.addEventListener("pointerup", function () { drag = null; });
  canvas.addEventListener("wheel", function (e) {
    if (!data) return;
    e.preventDefault();
    view.distance = Math.max(1, view.distance * Math.exp(e.deltaY * 0.001));
    moved = true;
    draw();
  }, { passive: false });
})();
