// The ekonte preview player: draws the characters of /animation.json as
// shaded figures (a capsule per bone, a ball for the head, nearest drawn
// last) on a canvas, by default through the storyboard's own camera, panel
// by panel (the "lens"); "Orbit" toggles a free camera orbiting the cast,
// which never goes below the floor. It plays, scrubs, shows the panel's
// name, its shot and the current line, and reloads the page when /events
// announces a new build. The mode, the orbit, the zoom, the time and whether
// it plays are kept across reloads in sessionStorage (this tab only).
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
  const orbitButton = document.getElementById("orbit");
  const hud = document.getElementById("hud");
  const colors = [[231, 76, 60], [93, 173, 226], [88, 214, 141], [175, 122, 197], [245, 176, 65], [72, 201, 176]];
  // The lowest the orbit looks from: just above the horizon, so the eye
  // stays above the floor (the orbit's centre is above it).
  const LOWEST_PITCH = 0.05;
  // Through the storyboard's camera (true) or orbiting (false).
  let lens = true;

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
      view.pitch = Math.max(LOWEST_PITCH, Math.min(1.4, s.pitch));
      view.distance = Math.max(1, s.distance);
      view.center = s.center.slice();
      moved = true;
    }
    if (finite(s.time) && s.time >= 0) {
      frame = Math.min(Math.floor(s.time * data.fps + 1e-6), Math.max(0, data.frames - 1));
    }
    if (typeof s.playing === "boolean") playing = s.playing;
    if (typeof s.lens === "boolean") setLens(s.lens);
    play.textContent = playing ? "Pause" : "Play";
    clockTime = frame / data.fps;
  }

  function store() {
    try {
      sessionStorage.setItem(STATE_KEY, JSON.stringify({
        yaw: view.yaw, pitch: view.pitch, distance: view.distance, center: view.center,
        moved: moved, time: frame / data.fps, playing: playing, lens: lens,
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
    view.center = [(lo[0] + hi[0]) / 2, Math.max(0.5, (lo[1] + hi[1]) / 2), (lo[2] + hi[2]) / 2];
    const size = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 2);
    view.distance = size * 1.8 + 2;
  }

  // The camera drawn through: the storyboard's at this frame, or the orbit.
  // Returns { eye, right, up, forward, tan } (tan: of half the vertical
  // field of view; ortho: half the vertical extent, for an orthographic one).
  function eyeNow() {
    const c = data.camera && data.camera[Math.min(frame, data.camera.length - 1)];
    if (lens && c) return basis(c.eye, c.target, c.fov_y ? Math.tan(c.fov_y / 2) : null, c.ortho ? c.ortho / 2 : null);
    const cp = Math.cos(view.pitch), sp = Math.sin(view.pitch);
    const eye = [
      view.center[0] + view.distance * cp * Math.sin(view.yaw),
      view.center[1] + view.distance * sp,
      view.center[2] + view.distance * cp * Math.cos(view.yaw),
    ];
    return basis(eye, view.center, Math.tan(Math.PI / 8), null);
  }

  function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
  function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
  function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
  function unit(a) { const n = Math.hypot(a[0], a[1], a[2]) || 1; return [a[0] / n, a[1] / n, a[2] / n]; }

  function basis(eye, target, tan, ortho) {
    const forward = unit(sub(target, eye));
    const up0 = Math.abs(forward[1]) > 0.999 ? [0, 0, -1] : [0, 1, 0];
    const right = unit(cross(forward, up0));
    return { eye: eye, right: right, up: cross(right, forward), forward: forward, tan: tan, ortho: ortho };
  }

  // Pixel position, depth and pixels per metre of world point `p`, or null
  // behind the eye.
  function project(cam, p) {
    const d = sub(p, cam.eye);
    const z = dot(d, cam.forward);
    const half = canvas.height / 2;
    let scale;
    if (cam.ortho) scale = half / cam.ortho;
    else if (z < 0.05) return null;
    else scale = half / (z * cam.tan);
    return [canvas.width / 2 + dot(d, cam.right) * scale, half - dot(d, cam.up) * scale, z, scale];
  }

  // A floor line, cut where it passes behind the eye.
  function floorLine(cam, a, b) {
    const za = dot(sub(a, cam.eye), cam.forward), zb = dot(sub(b, cam.eye), cam.forward);
    const near = 0.06;
    if (!cam.ortho) {
      if (za < near && zb < near) return;
      if (za < near) a = a.map(function (x, k) { return x + (b[k] - x) * (near - za) / (zb - za); });
      else if (zb < near) b = b.map(function (x, k) { return x + (a[k] - x) * (near - zb) / (za - zb); });
    }
    const pa = project(cam, a), pb = project(cam, b);
    if (!pa || !pb) return;
    ctx.beginPath();
    ctx.moveTo(pa[0], pa[1]);
    ctx.lineTo(pb[0], pb[1]);
    ctx.stroke();
  }

  // Body part radii (metres) by joint name.
  function radius(name) {
    if (/^(spine|chest|pelvis|neck)/.test(name)) return 0.09;
    if (/^(thigh)/.test(name)) return 0.075;
    if (/^(shin|upper_arm)/.test(name)) return 0.055;
    if (/^(foot|toe|forearm)/.test(name)) return 0.045;
    if (/^(hand)/.test(name)) return 0.04;
    if (/^(shoulder)/.test(name)) return 0.06;
    return 0.05;
  }

  function shade(rgb, k) {
    return "rgb(" + rgb.map(function (x) { return Math.round(Math.min(255, x * k)); }).join(",") + ")";
  }

  // Every bone of every character as a capsule, and heads as balls,
  // sorted far to near and lit from above the camera.
  function drawFigures(cam) {
    const parts = [];
    data.characters.forEach(function (c, n) {
      const f = c.positions[Math.min(frame, c.positions.length - 1)];
      if (!f) return;
      const at = function (j) { return [f[3 * j], f[3 * j + 1], f[3 * j + 2]]; };
      const rgb = colors[n % colors.length];
      for (const [p, j] of c.bones) {
        const a = at(p), b = at(j);
        const name = c.joints[p] || "";
        if (name === "head") {
          const centre = [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2];
          const r = Math.max(0.09, Math.hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2]) / 2);
          const q = project(cam, centre);
          if (q) parts.push({ z: q[2], ball: [q[0], q[1], r * q[3]], rgb: rgb });
          continue;
        }
        const pa = project(cam, a), pb = project(cam, b);
        if (!pa || !pb) continue;
        // Lit by how much the bone faces the light (up, towards the eye).
        const dir = unit(sub(b, a));
        const light = 0.75 + 0.35 * (1 - Math.abs(dot(dir, cam.forward)));
        parts.push({ z: (pa[2] + pb[2]) / 2, from: pa, to: pb, width: 2 * radius(name) * (pa[3] + pb[3]) / 2, rgb: rgb, light: light });
      }
    });
    parts.sort(function (a, b) { return b.z - a.z; });
    ctx.lineCap = "round";
    for (const s of parts) {
      if (s.ball) {
        const [x, y, r] = s.ball;
        const g = ctx.createRadialGradient(x - r / 3, y - r / 3, r / 6, x, y, r);
        g.addColorStop(0, shade(s.rgb, 1.35));
        g.addColorStop(1, shade(s.rgb, 0.7));
        ctx.fillStyle = g;
        ctx.beginPath();
        ctx.arc(x, y, Math.max(1.5, r), 0, 2 * Math.PI);
        ctx.fill();
        continue;
      }
      const w = Math.max(2, s.width);
      ctx.strokeStyle = shade(s.rgb, 0.45);
      ctx.lineWidth = w + 2;
      ctx.beginPath(); ctx.moveTo(s.from[0], s.from[1]); ctx.lineTo(s.to[0], s.to[1]); ctx.stroke();
      ctx.strokeStyle = shade(s.rgb, s.light);
      ctx.lineWidth = w;
      ctx.beginPath(); ctx.moveTo(s.from[0], s.from[1]); ctx.lineTo(s.to[0], s.to[1]); ctx.stroke();
    }
  }

  function panelAt(f) {
    let found = null;
    for (const p of data.panels) if (p.start_frame <= f && f < p.end_frame) found = p;
    return found;
  }

  function draw() {
    const cam = eyeNow();
    // Sky and floor: the horizon where the camera sees it.
    ctx.fillStyle = "#1e1f26";
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    ctx.lineWidth = 1;
    ctx.strokeStyle = "#3a3c48";
    const cx = Math.round(cam.eye[0]), cz = Math.round(cam.eye[2]);
    for (let i = -12; i <= 12; i++) {
      floorLine(cam, [cx + i, 0, cz - 12], [cx + i, 0, cz + 12]);
      floorLine(cam, [cx - 12, 0, cz + i], [cx + 12, 0, cz + i]);
    }
    drawFigures(cam);
    const t = frame / data.fps;
    clock.textContent = t.toFixed(2) + " s";
    scrub.value = String(frame);
    canvas.dataset.view = [view.yaw, view.pitch, view.distance].map(function (x) { return x.toFixed(4); }).join(" ");
    canvas.dataset.mode = lens ? "lens" : "orbit";
    canvas.dataset.eye = cam.eye.map(function (x) { return x.toFixed(3); }).join(" ");
    const cue = data.dialogue.find(function (d) { return d.start <= t && t < d.end; });
    subtitle.textContent = cue ? cue.speaker + ": " + cue.text : "";
    const p = panelAt(frame);
    if (hud) {
      hud.textContent = p ? (p.name ? "\u201c" + p.name + "\u201d \u2014 " : "") + p.shot +
        (p.moves && p.moves.length ? "; camera " + p.moves.join(", then ") : "") +
        (lens ? "" : " (orbiting)") : "";
    }
    canvas.dataset.frame = String(frame);
  }

  function setLens(on) {
    lens = on;
    if (orbitButton) {
      orbitButton.textContent = on ? "Orbit" : "Through the lens";
      orbitButton.setAttribute("aria-pressed", on ? "false" : "true");
    }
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
  if (orbitButton) orbitButton.addEventListener("click", function () { if (data) { setLens(!lens); draw(); } });
  document.addEventListener("keydown", function (e) {
    if (e.key === " " && data && e.target === document.body) { e.preventDefault(); setPlaying(!playing); }
    if (e.key === "o" && data && e.target === document.body) { setLens(!lens); draw(); }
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
    // Dragging looks around: it leaves the lens for the orbit.
    if (lens) setLens(false);
    view.yaw -= (e.clientX - drag[0]) * 0.01;
    view.pitch = Math.max(LOWEST_PITCH, Math.min(1.4, view.pitch + (e.clientY - drag[1]) * 0.01));
    moved = true;
    drag = [e.clientX, e.clientY];
    draw();
  });
  canvas.addEventListener("pointerup", function () { drag = null; });
  canvas.addEventListener("wheel", function (e) {
    if (!data) return;
    e.preventDefault();
    if (lens) setLens(false);
    view.distance = Math.max(1, view.distance * Math.exp(e.deltaY * 0.001));
    moved = true;
    draw();
  }, { passive: false });
})();
