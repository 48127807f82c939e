// rolesoccer monitor page: draws frames received over the websocket /ws on a canvas.
// Live: each drawn frame is acknowledged ("next"), so the server keeps at most two frames in
// flight and a slow page (or a hidden one: no animation frames) simply skips cycles. Replay: the page asks for "frame N" itself and
// keeps the clock (play, pause, step, speed, seek, next goal).
// Frame layout: see coach/monitor/frames.py. No libraries, no network access but /ws.
"use strict";

(function () {
  const PITCH_HALF_L = 52.5, PITCH_HALF_W = 34.0, MARGIN = 5.0;
  const COLORS = {
    pitch: "#2f7d32", pitchDark: "#2a7030", line: "#f2f2f2",
    left: "#ffd700", leftGoalie: "#37d35a", right: "#ff5a4a", rightGoalie: "#c27cff",
    ball: "#ffffff", outline: "#101010", neck: "#ffffff",
  };
  const P = { SIDE: 0, UNUM: 1, TYPE: 2, STATE: 3, X: 4, Y: 5, VX: 6, VY: 7, BODY: 8, NECK: 9,
    VQ: 10, VW: 11, STAMINA: 12, EFFORT: 13, RECOVERY: 14, CAPACITY: 15, AX: 16, AY: 17,
    FDIST: 18, FDIR: 19, FSIDE: 20, FNUM: 21 };
  const ST = { GOALIE: 0x8, KICK: 0x2, KICK_FAULT: 0x4, CATCH: 0x10, CATCH_FAULT: 0x20,
    BALL_COLLIDE: 0x400, PLAYER_COLLIDE: 0x800, TACKLE: 0x1000, TACKLE_FAULT: 0x2000,
    POST_COLLIDE: 0x10000, FOUL_CHARGED: 0x20000, YELLOW: 0x40000, RED: 0x80000 };

  const $ = (id) => document.getElementById(id);
  const canvas = $("field");
  const ctx = canvas.getContext("2d", { alpha: false });  // opaque: cheaper to composite

  const m = {
    mode: null, field: { stamina_max: 8000, visible_distance: 3, player_size: 0.3,
      ball_size: 0.085, goal_width: 14.02, types: {} },
    frame: null, log: null, index: 0, pending: 0, playing: false, speed: 1, inFlight: false,
    wanted: null, selected: null, msgs: [], unacked: 0,
    colors: COLORS,
    stats: { framesReceived: 0, frameBytes: 0, drawn: 0, fps: 0, lastDrawMs: 0 },
    lastDrawn: null, ws: null,
  };
  window.monitor = m;

  // ------------------------------------------------------------------ geometry
  let view = { scale: 1, ox: 0, oy: 0, w: 0, h: 0 };
  function layout() {
    const dpr = window.devicePixelRatio || 1;
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
      canvas.width = Math.round(w * dpr);
      canvas.height = Math.round(h * dpr);
    }
    const scale = Math.min(w / (2 * (PITCH_HALF_L + MARGIN)), h / (2 * (PITCH_HALF_W + MARGIN)));
    view = { scale, ox: w / 2, oy: h / 2, w, h, dpr };
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  }
  // Field metres to canvas CSS pixels (rcssserver's y axis points down the screen).
  function toCanvas(x, y) { return [view.ox + x * view.scale, view.oy + y * view.scale]; }
  m.toCanvas = toCanvas;

  // ------------------------------------------------------------------ drawing
  // The field is drawn once per canvas size into an offscreen canvas, then copied each frame.
  let fieldCache = null, fieldKey = "";
  function drawField() {
    const key = `${canvas.width}x${canvas.height}:${m.field.goal_width}`;
    if (key !== fieldKey) {
      fieldCache = document.createElement("canvas");
      fieldCache.width = canvas.width;
      fieldCache.height = canvas.height;
      const c = fieldCache.getContext("2d", { alpha: false });
      c.setTransform(view.dpr, 0, 0, view.dpr, 0, 0);
      paintField(c);
      fieldKey = key;
    }
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(fieldCache, 0, 0);
    ctx.setTransform(view.dpr, 0, 0, view.dpr, 0, 0);
  }

  function paintField(ctx) {
    const s = view.scale;
    ctx.fillStyle = COLORS.pitch;
    ctx.fillRect(0, 0, view.w, view.h);
    ctx.fillStyle = COLORS.pitchDark;
    for (let i = 0; i < 10; i += 2) {
      const [x0] = toCanvas(-PITCH_HALF_L + i * 10.5, 0);
      ctx.fillRect(x0, view.oy - PITCH_HALF_W * s, 10.5 * s, 2 * PITCH_HALF_W * s);
    }
    ctx.strokeStyle = COLORS.line;
    ctx.lineWidth = Math.max(1, 0.12 * s);
    const rect = (x0, y0, x1, y1) => {
      const [a, b] = toCanvas(x0, y0), [c, d] = toCanvas(x1, y1);
      ctx.strokeRect(a, b, c - a, d - b);
    };
    rect(-PITCH_HALF_L, -PITCH_HALF_W, PITCH_HALF_L, PITCH_HALF_W);
    ctx.beginPath();
    ctx.moveTo(...toCanvas(0, -PITCH_HALF_W));
    ctx.lineTo(...toCanvas(0, PITCH_HALF_W));
    ctx.stroke();
    ctx.beginPath();
    ctx.arc(view.ox, view.oy, 9.15 * s, 0, 2 * Math.PI);
    ctx.stroke();
    const gw = (m.field.goal_width || 14.02) / 2;
    for (const sx of [-1, 1]) {
      const x = sx * PITCH_HALF_L;
      rect(x, -20.16, x - sx * 16.5, 20.16);
      rect(x, -9.16, x - sx * 5.5, 9.16);
      ctx.beginPath();
      const [px, py] = toCanvas(x - sx * 11, 0);
      ctx.arc(px, py, Math.max(1.5, 0.25 * s), 0, 2 * Math.PI);
      ctx.fillStyle = COLORS.line;
      ctx.fill();
      ctx.beginPath();  // the penalty arc outside the area
      const a = Math.acos(5.5 / 9.15);
      if (sx < 0) ctx.arc(px, py, 9.15 * s, -a, a);
      else ctx.arc(px, py, 9.15 * s, Math.PI - a, Math.PI + a);
      ctx.stroke();
      ctx.fillStyle = "#d8d8d8";  // the goal, behind the line
      const [g0, g1] = toCanvas(x, -gw), [g2, g3] = toCanvas(x + sx * 2.44, gw);
      ctx.fillRect(Math.min(g0, g2), g1, Math.abs(g2 - g0), g3 - g1);
    }
    ctx.fillStyle = "#000";
    ctx.beginPath();
    ctx.arc(view.ox, view.oy, Math.max(1.5, 0.2 * s), 0, 2 * Math.PI);
    ctx.fillStyle = COLORS.line;
    ctx.fill();
  }

  function playerRadius() { return Math.max(7, (m.field.player_size || 0.3) * view.scale * 2.2); }
  function playerColor(p) {
    const goalie = (p[P.STATE] & ST.GOALIE) !== 0;
    if (p[P.SIDE] === 0) return goalie ? COLORS.leftGoalie : COLORS.left;
    return goalie ? COLORS.rightGoalie : COLORS.right;
  }
  const rad = (deg) => (deg * Math.PI) / 180;

  function drawCone(p) {
    const [cx, cy] = toCanvas(p[P.X], p[P.Y]);
    const dir = rad((p[P.BODY] || 0) + (p[P.NECK] || 0));
    const half = rad((p[P.VW] || 90) / 2);
    const far = 40 * view.scale;
    ctx.beginPath();
    ctx.moveTo(cx, cy);
    ctx.arc(cx, cy, far, dir - half, dir + half);
    ctx.closePath();
    ctx.fillStyle = p[P.SIDE] === 0 ? "rgba(255,215,0,0.10)" : "rgba(255,90,74,0.10)";
    ctx.fill();
    ctx.strokeStyle = "rgba(255,255,255,0.35)";
    ctx.lineWidth = 1;
    ctx.stroke();
    ctx.beginPath();
    ctx.arc(cx, cy, (m.field.visible_distance || 3) * view.scale, 0, 2 * Math.PI);
    ctx.stroke();
  }

  function drawPlayer(p, showStamina) {
    const [cx, cy] = toCanvas(p[P.X], p[P.Y]);
    const r = playerRadius();
    const state = p[P.STATE];
    if (p[P.AX] !== null && p[P.AX] !== undefined) {  // pointing arm
      ctx.beginPath();
      ctx.moveTo(cx, cy);
      ctx.lineTo(...toCanvas(p[P.AX], p[P.AY]));
      ctx.strokeStyle = "rgba(255,255,255,0.6)";
      ctx.setLineDash([4, 3]);
      ctx.lineWidth = 1;
      ctx.stroke();
      ctx.setLineDash([]);
    }
    ctx.beginPath();
    ctx.arc(cx, cy, r, 0, 2 * Math.PI);
    ctx.fillStyle = playerColor(p);
    ctx.fill();
    ctx.lineWidth = 1.5;
    ctx.strokeStyle = (state & (ST.BALL_COLLIDE | ST.PLAYER_COLLIDE | ST.POST_COLLIDE))
      ? "#ff2020" : COLORS.outline;
    ctx.stroke();
    if (state & (ST.KICK | ST.CATCH | ST.TACKLE)) {
      ctx.beginPath();
      ctx.arc(cx, cy, r + 2.5, 0, 2 * Math.PI);
      ctx.strokeStyle = state & ST.TACKLE ? "#ff9f1a" : "#ffffff";
      ctx.lineWidth = 1.5;
      ctx.stroke();
    }
    const body = rad(p[P.BODY] || 0);
    ctx.beginPath();  // body direction: a radius
    ctx.moveTo(cx, cy);
    ctx.lineTo(cx + r * Math.cos(body), cy + r * Math.sin(body));
    ctx.strokeStyle = COLORS.outline;
    ctx.lineWidth = 2;
    ctx.stroke();
    const face = rad((p[P.BODY] || 0) + (p[P.NECK] || 0));
    ctx.beginPath();  // where it looks (body + neck): a tick outside the disc
    ctx.moveTo(cx + r * Math.cos(face), cy + r * Math.sin(face));
    ctx.lineTo(cx + (r + 6) * Math.cos(face), cy + (r + 6) * Math.sin(face));
    ctx.strokeStyle = COLORS.neck;
    ctx.lineWidth = 2;
    ctx.stroke();
    ctx.font = `600 ${Math.max(10, Math.round(r * 1.2))}px system-ui, sans-serif`;
    ctx.fillStyle = "#ffffff";
    ctx.textAlign = "left";
    ctx.textBaseline = "bottom";
    ctx.fillText(String(p[P.UNUM]), cx + r * 0.8, cy - r * 0.7);
    if (state & (ST.YELLOW | ST.RED)) {
      ctx.fillStyle = state & ST.RED ? "#ff0000" : "#ffee00";
      ctx.fillRect(cx - r - 5, cy - r - 2, 4, 6);
    }
    if (showStamina && p[P.STAMINA] !== null) {
      const f = Math.max(0, Math.min(1, p[P.STAMINA] / (m.field.stamina_max || 8000)));
      const w = 2 * r, y = cy + r + 3;
      ctx.fillStyle = "rgba(0,0,0,0.6)";
      ctx.fillRect(cx - r, y, w, 4);
      ctx.fillStyle = f > 0.5 ? "#5ee35e" : f > 0.25 ? "#f3d23b" : "#ff4a3a";
      ctx.fillRect(cx - r, y, w * f, 4);
    }
  }

  function drawBall(b) {
    const [cx, cy] = toCanvas(b[0], b[1]);
    const r = Math.max(4, (m.field.ball_size || 0.085) * view.scale * 3);
    ctx.beginPath();
    ctx.arc(cx, cy, r, 0, 2 * Math.PI);
    ctx.fillStyle = COLORS.ball;
    ctx.fill();
    ctx.lineWidth = 1.5;
    ctx.strokeStyle = COLORS.outline;
    ctx.stroke();
  }

  let fpsCount = 0, fpsT0 = performance.now();
  function draw() {
    const t0 = performance.now();
    layout();
    drawField();
    const f = m.frame;
    const drawnPlayers = [];
    if (f) {
      const cones = $("cones").checked;
      const stamina = $("stamina").checked;
      for (const p of f.p) {
        if (cones || (m.selected && m.selected[0] === p[P.SIDE] && m.selected[1] === p[P.UNUM])) {
          drawCone(p);
        }
      }
      for (const p of f.p) {
        drawPlayer(p, stamina);
        const [cx, cy] = toCanvas(p[P.X], p[P.Y]);
        drawnPlayers.push({ side: p[P.SIDE], unum: p[P.UNUM], x: p[P.X], y: p[P.Y], cx, cy,
          body: p[P.BODY], color: playerColor(p) });
      }
      drawBall(f.b);
      const [bx, by] = toCanvas(f.b[0], f.b[1]);
      m.lastDrawn = { t: f.t, st: f.st, i: f.i, players: drawnPlayers,
        ball: { x: f.b[0], y: f.b[1], cx: bx, cy: by }, radius: playerRadius(),
        dpr: view.dpr };
      showSelected();
    }
    m.stats.drawn += 1;
    m.stats.lastDrawMs = performance.now() - t0;
    fpsCount += 1;
  }
  setInterval(() => {  // frames drawn per second, over the last second
    const now = performance.now();
    m.stats.fps = (fpsCount * 1000) / (now - fpsT0);
    fpsCount = 0;
    fpsT0 = now;
    showRates();
  }, 1000);

  // ------------------------------------------------------------------ text
  function showBoard(f) {
    const name = (t) => (t[0] === null || t[0] === undefined ? "–" : t[0]);
    $("team-l").textContent = name(f.tm[0]);
    $("team-r").textContent = name(f.tm[1]);
    const pens = (t) => (t[2] || t[3] ? ` (${t[2]})` : "");
    $("score-l").textContent = String(f.tm[0][1]) + pens(f.tm[0]);
    $("score-r").textContent = String(f.tm[1][1]) + pens(f.tm[1]);
    $("playmode").textContent = f.pm;
    $("cycle").textContent = `cycle ${f.t}` + (f.st ? ` · stoppage ${f.st}` : "");
  }

  function showRates() {
    const s = m.stats;
    const parts = [`page ${s.fps.toFixed(0)} frames/s`];
    if (m.frame && m.frame.rate !== undefined) parts.unshift(`server ${m.frame.rate} cycles/s`);
    if (s.framesReceived) parts.push(`${Math.round(s.frameBytes / s.framesReceived)} B/frame`);
    $("rates").textContent = parts.join(" · ");
  }

  function showSelected() {
    const box = $("selected");
    if (!m.selected || !m.frame) return;
    const p = m.frame.p.find((q) => q[P.SIDE] === m.selected[0] && q[P.UNUM] === m.selected[1]);
    if (!p) { box.textContent = "The selected player is not on the field."; return; }
    const team = m.frame.tm[p[P.SIDE]][0] || (p[P.SIDE] === 0 ? "left" : "right");
    const rows = [
      ["player", `${team} ${p[P.UNUM]}${p[P.STATE] & ST.GOALIE ? " (goalie)" : ""}, type ${p[P.TYPE]}`],
      ["position", `${p[P.X]}, ${p[P.Y]}`], ["velocity", `${p[P.VX]}, ${p[P.VY]}`],
      ["body / neck", `${p[P.BODY]}° / ${p[P.NECK]}°`],
      ["view", `${p[P.VQ] ? "high" : "low"}, ${p[P.VW]}°`],
      ["stamina", `${p[P.STAMINA]} (effort ${p[P.EFFORT]}, recovery ${p[P.RECOVERY]}` +
        (p[P.CAPACITY] !== null ? `, capacity ${p[P.CAPACITY]})` : ")")],
      ["state", "0x" + p[P.STATE].toString(16)],
    ];
    const table = document.createElement("table");
    for (const [k, v] of rows) {
      const tr = table.insertRow();
      tr.insertCell().textContent = k;
      tr.insertCell().textContent = v;
    }
    box.replaceChildren(table);
  }

  function renderMessages() {
    const list = $("messages");
    const log = $("logboard").checked;
    const items = m.msgs.filter((x) => log || x[1] !== 2).slice(-80);
    list.replaceChildren(...items.map((x) => {
      const li = document.createElement("li");
      if (x[1] === 2) li.className = "log";
      else if (x[1] === 0) li.className = "mode";
      const t = document.createElement("span");
      t.className = "t";
      t.textContent = String(x[0]);
      li.append(t, document.createTextNode(x[2]));
      return li;
    }));
    list.scrollTop = list.scrollHeight;
  }

  function notice(text) {
    const n = $("notice");
    n.textContent = text || "";
    n.hidden = !text;
  }

  // ------------------------------------------------------------------ replay clock
  const CYCLE_MS = 100;
  let clockT = 0, clockAcc = 0;
  function request(i) {
    if (!m.log || m.ws === null || m.ws.readyState !== WebSocket.OPEN) return;
    i = Math.max(0, Math.min(m.log.n - 1, Math.round(i)));
    if (m.inFlight) { m.wanted = i; return; }
    m.inFlight = true;
    m.pending = i;
    m.wanted = null;
    m.ws.send(`frame ${i}`);
  }
  // The frame a step counts from: the last one asked for, not the one on screen. Two quick
  // clicks of "back" while the first frame is on its way go back two frames, not one.
  function aimed() {
    if (m.wanted !== null) return m.wanted;
    return m.inFlight ? m.pending : m.index;
  }
  function stepBy(n) { setPlaying(false); request(aimed() + n); }
  function setPlaying(on) {
    m.playing = on && m.log !== null && m.index < m.log.n - 1;
    $("play").innerHTML = m.playing ? "&#10074;&#10074;" : "&#9654;";
    clockT = performance.now();
    clockAcc = 0;
  }
  function tick(now) {
    if (m.mode === "replay" && m.playing && m.log) {
      clockAcc += now - clockT;
      const steps = Math.floor(clockAcc / (CYCLE_MS / m.speed));
      if (steps > 0 && !m.inFlight) {
        clockAcc -= steps * (CYCLE_MS / m.speed);
        const target = Math.min(m.log.n - 1, m.index + steps);
        request(target);
        if (target >= m.log.n - 1) setPlaying(false);
      } else if (m.inFlight) {
        clockAcc = Math.min(clockAcc, 4 * (CYCLE_MS / m.speed));
      }
    }
    clockT = now;
    requestAnimationFrame(tick);
  }
  requestAnimationFrame(tick);

  function nextGoal() {
    if (!m.log) return;
    const lead = 50;  // five seconds of play before the goal
    const g = m.log.goals.find((i) => i - lead > m.index);
    if (g === undefined) return;
    request(Math.max(0, g - lead));
    setPlaying(true);
  }

  // ------------------------------------------------------------------ connection
  let drawPending = false;
  function scheduleDraw() {
    if (drawPending) return;
    drawPending = true;
    requestAnimationFrame(() => {
      drawPending = false;
      draw();
      // one "next" per frame received: the monitor sends a new one for each (two in flight)
      while (m.mode === "live" && m.ws && m.ws.readyState === WebSocket.OPEN && m.unacked > 0) {
        m.unacked -= 1;
        m.ws.send("next");
      }
    });
  }

  function onMessage(ev) {
    const msg = JSON.parse(ev.data);
    switch (msg.type) {
      case "hello":
        m.mode = msg.mode;
        m.field = Object.assign(m.field, msg.field || {});
        $("replay").hidden = msg.mode !== "replay";
        document.title = `rolesoccer ${msg.mode === "replay" ? "replay" : "monitor"}: ${msg.source}`;
        if (msg.mode === "replay") $("status").textContent = `${msg.source} (${msg.protocol})`;
        break;
      case "status":
        $("status").textContent = msg.text;
        break;
      case "log":
        m.log = msg;
        $("seek").max = String(Math.max(0, msg.n - 1));
        notice(msg.stopped ? `This log is damaged: ${msg.stopped}. Showing the ${msg.n} frames ` +
          `before (cycles ${msg.first}-${msg.last}).` : "");
        m.inFlight = false;
        request(msg.start || 0);
        break;
      case "msgs":
        m.msgs.push(...msg.items);
        if (m.msgs.length > 400) m.msgs.splice(0, m.msgs.length - 400);
        renderMessages();
        break;
      case "frame":
        m.stats.framesReceived += 1;
        m.stats.frameBytes += ev.data.length;
        m.frame = msg;
        showBoard(msg);
        if (m.mode === "replay") {
          m.inFlight = false;
          m.index = msg.i;
          $("seek").value = String(msg.i);
          $("seek-label").textContent = `frame ${msg.i + 1} of ${m.log.n} · cycle ${msg.t}` +
            ` of ${m.log.last}`;
          m.msgs = msg.m || [];
          renderMessages();
          if (m.wanted !== null) request(m.wanted);
        } else {
          m.unacked += 1;
        }
        scheduleDraw();
        break;
      default:
        break;
    }
  }

  function connect() {
    const ws = new WebSocket(`ws://${location.host}/ws`);
    m.ws = ws;
    ws.onmessage = onMessage;
    ws.onopen = () => { m.inFlight = false; m.unacked = 0; };
    ws.onclose = () => {
      m.ws = null;
      $("status").textContent = "the monitor program is not answering; reconnecting…";
      setTimeout(connect, 1000);
    };
  }

  // ------------------------------------------------------------------ controls
  $("play").onclick = () => setPlaying(!m.playing);
  $("step").onclick = () => stepBy(1);
  $("back").onclick = () => stepBy(-1);
  $("next-goal").onclick = nextGoal;
  $("speed").onchange = (e) => { m.speed = Number(e.target.value) || 1; };
  $("seek").oninput = (e) => request(Number(e.target.value));
  $("cones").onchange = scheduleDraw;
  $("stamina").onchange = scheduleDraw;
  $("logboard").onchange = renderMessages;
  document.addEventListener("keydown", (e) => {
    if (m.mode !== "replay" || e.target.tagName === "SELECT") return;
    if (e.key === " ") { setPlaying(!m.playing); e.preventDefault(); }
    else if (e.key === "ArrowRight") stepBy(1);
    else if (e.key === "ArrowLeft") stepBy(-1);
    else if (e.key === "End") { setPlaying(false); request(m.log ? m.log.n - 1 : 0); }
    else if (e.key === "Home") { setPlaying(false); request(0); }
    else if (e.key === "g" || e.key === "G") nextGoal();
  });
  canvas.addEventListener("click", (e) => {
    if (!m.frame) return;
    const rect = canvas.getBoundingClientRect();
    const x = e.clientX - rect.left, y = e.clientY - rect.top;
    let best = null, bestD = (playerRadius() + 6) ** 2;
    for (const p of m.frame.p) {
      const [cx, cy] = toCanvas(p[P.X], p[P.Y]);
      const d = (cx - x) ** 2 + (cy - y) ** 2;
      if (d < bestD) { best = p; bestD = d; }
    }
    m.selected = best ? [best[P.SIDE], best[P.UNUM]] : null;
    if (!best) $("selected").textContent = "Click a player for its details and view cone.";
    scheduleDraw();
  });
  window.addEventListener("resize", scheduleDraw);

  layout();
  draw();
  connect();
})();
