// maglaunch 3-D replay: the run's time series (inlined as JSON in #run-data) drawn with
// three.js (window.THREE) and linked uPlot time plots. Everything is in this page: no request
// leaves it.
//
// Frames: the run's track frame is x forward along the track, y to the right, z down, heights
// positive up; three.js is y up. The scene maps track (x, y, h) to three (X, Y, Z) =
// (x, h, y): right-handed (forward x up = right). Attitudes are the CSV's Euler angles (roll
// right side down > 0, pitch nose up > 0, yaw nose right > 0, ZYX): about three's X, Z and -Y,
// intrinsic order yaw, pitch, roll = three's Euler order 'YZX' with (roll, -yaw, pitch).
//
// The cart's heights, lateral offsets and angles are millimetres and milliradians on a 1.4 m
// track gauge: they are drawn multiplied by an exaggeration factor (shown on screen), and the
// UAV rides the exaggerated cart while attached (then keeps the offset it had at separation);
// a landing's UAV flies with the offset the cart has at the touchdown, and rides it from then
// on (on the pads, then captured).
(function () {
  "use strict";
  const data = JSON.parse(document.getElementById("run-data").textContent);
  const THREE = window.THREE;
  const col = data.columns;
  const n = col.t_s.length;
  const has = (name) => Array.isArray(col[name]) && col[name].some((v) => v !== null);
  const val = (name, i) => (has(name) ? col[name][i] ?? NaN : NaN);
  const hasCart = has("cart_x_m");
  const hasUav = has("uav_x_m");
  const geo = data.geometry;
  let exaggeration = data.exaggeration;
  const tSep = data.separation_t_s;
  const iSep = tSep === null ? -1 : col.t_s.findIndex((t) => t >= tSep);
  const tTd = data.touchdown_t_s ?? null;
  const iTd = tTd === null ? -1 : col.t_s.findIndex((t) => t >= tTd);
  // The row whose exaggerated cart offset the UAV is drawn with at row i.
  const rideRow = (i) => (iSep >= 0 && i > iSep ? iSep : iTd >= 0 && i < iTd ? iTd : i);

  // ---- scene -------------------------------------------------------------------------------
  const host = document.getElementById("scene");
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.domElement.id = "scene-canvas";
  host.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xdde6ee);
  const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 2000);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 1.6));
  const sun = new THREE.DirectionalLight(0xffffff, 1.8);
  sun.position.set(-5, 12, 8);
  scene.add(sun);

  const mat = (color) => new THREE.MeshStandardMaterial({ color, roughness: 0.7, metalness: 0.1 });
  const box = (sx, sy, sz, color) => new THREE.Mesh(new THREE.BoxGeometry(sx, sy, sz), mat(color));

  const trackLength = geo.track_length_m ?? Math.max(10, (hasUav ? Math.max(...col.uav_x_m.filter(Number.isFinite)) : 0));
  const ground = new THREE.Mesh(new THREE.PlaneGeometry(trackLength + 200, 200), mat(0xb9c4a5));
  ground.rotation.x = -Math.PI / 2;
  ground.position.set(trackLength / 2, -0.012, 0);
  scene.add(ground);
  // A 1 m grid over the ground (5 m lines darker): the eye needs it to see motion.
  const grid = new THREE.GridHelper(Math.ceil(trackLength + 40), Math.ceil(trackLength + 40), 0x5f6b4e, 0x8e9a7c);
  grid.position.set(trackLength / 2, -0.011, 0);
  scene.add(grid);
  if (hasCart) {
    // Rails: magnets 60 mm wide, their top surface at height 0, one under each support line.
    for (const side of [-1, 1]) {
      const rail = box(trackLength, 0.0106, 0.06, 0x2f3e57);
      rail.position.set(trackLength / 2, -0.0053, side * geo.half_gauge_m);
      scene.add(rail);
    }
    const end = box(0.05, 0.4, 2 * geo.half_gauge_m + 0.2, 0xaa2222);
    end.position.set(trackLength, 0.2, 0);
    scene.add(end);
  }
  if (iSep >= 0 && hasCart) {
    // The separation point: a green gate across the track.
    const x = val("cart_x_m", iSep);
    const gate = box(0.02, 0.6, 2 * geo.half_gauge_m + 0.3, 0x1f9d55);
    gate.position.set(x, 0.3, 0);
    scene.add(gate);
  }

  if (iTd >= 0 && hasCart) {
    // The touchdown point: an orange gate across the track.
    const x = val("cart_x_m", iTd);
    const gate = box(0.02, 0.6, 2 * geo.half_gauge_m + 0.3, 0xe07b1f);
    gate.position.set(x, 0.3, 0);
    scene.add(gate);
  }

  const cart = new THREE.Group();
  const supports = [];
  if (hasCart) {
    const hw = geo.half_wheelbase_m;
    const hg = geo.half_gauge_m;
    const plate = box(2 * hw + 0.12, 0.008, 2 * hg + 0.08, 0x9aa3ad);
    plate.position.y = 0.036;
    cart.add(plate);
    // The four supports (cryostats with the YBCO bulks): front-left, front-right, rear-left,
    // rear-right, their bottoms at the cart's reference height.
    for (const [sx, sy] of [[1, -1], [1, 1], [-1, -1], [-1, 1]]) {
      const s = box(0.07, 0.032, 0.05, 0x3d7cc9);
      s.position.set(sx * hw, 0.016, sy * hg);
      cart.add(s);
      supports.push(s);
    }
    scene.add(cart);
  }

  const uav = new THREE.Group();
  if (hasUav) {
    // A flying wing of the Bullit's span and length: a delta planform and a fin.
    const span = geo.uav_span_m ?? 0.84;
    const len = geo.uav_length_m ?? 0.68;
    const g = new THREE.BufferGeometry();
    const v = [len / 2, 0, 0, -len / 2, 0, -span / 2, -len / 3, 0, 0, len / 2, 0, 0, -len / 3, 0, 0, -len / 2, 0, span / 2];
    g.setAttribute("position", new THREE.Float32BufferAttribute(v, 3));
    g.computeVertexNormals();
    const wingMat = new THREE.MeshStandardMaterial({ color: 0xe07b1f, side: THREE.DoubleSide });
    uav.add(new THREE.Mesh(g, wingMat));
    const fin = box(0.16, 0.09, 0.006, 0xb85c10);
    fin.position.set(-len / 3, 0.045, 0);
    uav.add(fin);
    uav.rotation.order = "YZX";
    scene.add(uav);
  }
  // The UAV's whole path, faint, drawn once (updated when the exaggeration changes).
  let trail = null;
  const drawTrail = () => {
    if (!hasUav) return;
    if (trail) scene.remove(trail);
    const pts = [];
    for (let i = 0; i < n; i += Math.max(1, Math.floor(n / 2000))) {
      if (!Number.isFinite(val("uav_x_m", i))) continue;
      const j = rideRow(i);
      const lift = hasCart ? (exaggeration - 1) * (val("cart_h_m", j) || 0) : 0;
      pts.push(new THREE.Vector3(val("uav_x_m", i), val("uav_h_m", i) + lift, val("uav_y_m", i) || 0));
    }
    trail = new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts), new THREE.LineBasicMaterial({ color: 0x7a4a12 }));
    scene.add(trail);
  };
  drawTrail();
  cart.rotation.order = "YZX";

  const windy = ["wind_x_m_s", "wind_y_m_s", "wind_h_m_s"].some((c) => has(c) && col[c].some((v) => Math.abs(v) > 1e-3));
  const arrow = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 1, 0x1565c0, 0.25, 0.15);
  arrow.visible = false;
  if (windy) scene.add(arrow);

  // ---- pose at a frame ---------------------------------------------------------------------
  const pose = (i) => {
    const k = exaggeration;
    if (hasCart && Number.isFinite(val("cart_x_m", i))) {
      cart.visible = true;
      cart.position.set(val("cart_x_m", i), k * val("cart_h_m", i), k * val("cart_y_m", i));
      cart.rotation.set(k * val("cart_roll_rad", i), -k * val("cart_yaw_rad", i), k * val("cart_pitch_rad", i));
    } else {
      cart.visible = false;
    }
    if (hasUav && Number.isFinite(val("uav_x_m", i))) {
      // Ride the exaggerated cart while attached; keep the separation's offset after.
      const j = rideRow(i);
      const lift = hasCart ? (k - 1) * (val("cart_h_m", j) || 0) : 0;
      const side = hasCart ? (k - 1) * (val("cart_y_m", j) || 0) : 0;
      uav.position.set(val("uav_x_m", i), val("uav_h_m", i) + lift, val("uav_y_m", i) + side);
      uav.rotation.set(val("uav_roll_rad", i), -val("uav_yaw_rad", i), val("uav_pitch_rad", i));
    }
    if (windy) {
      const w = new THREE.Vector3(val("wind_x_m_s", i) || 0, val("wind_h_m_s", i) || 0, val("wind_y_m_s", i) || 0);
      const speed = w.length();
      arrow.visible = speed > 1e-3;
      if (arrow.visible) {
        const at = (hasUav ? uav.position : cart.position).clone().add(new THREE.Vector3(0, 1.0, 0));
        arrow.position.copy(at.sub(w.clone().normalize().multiplyScalar(0.15 * speed)));
        arrow.setDirection(w.clone().normalize());
        arrow.setLength(0.15 * speed + 0.2, 0.2, 0.12);
      }
    }
  };

  // ---- camera: orbit about a target that follows the chosen body -----------------------------
  const orbit = { distance: 4.5, azimuth: -2.3, elevation: 0.3, target: new THREE.Vector3() };
  const followBox = document.getElementById("follow");
  const targetSel = document.getElementById("target");
  if (!hasUav) targetSel.value = "cart";
  if (!hasCart) targetSel.value = "uav";
  const placeCamera = () => {
    if (followBox.checked) {
      const body = targetSel.value === "uav" && hasUav ? uav : cart;
      orbit.target.copy(body.position);
    }
    const { distance: d, azimuth: a, elevation: e } = orbit;
    camera.position.set(
      orbit.target.x + d * Math.cos(e) * Math.cos(a),
      orbit.target.y + d * Math.sin(e),
      orbit.target.z + d * Math.cos(e) * Math.sin(a)
    );
    camera.lookAt(orbit.target);
  };
  let drag = null;
  renderer.domElement.addEventListener("pointerdown", (ev) => (drag = { x: ev.clientX, y: ev.clientY }));
  window.addEventListener("pointerup", () => (drag = null));
  window.addEventListener("pointermove", (ev) => {
    if (!drag) return;
    orbit.azimuth += 0.005 * (ev.clientX - drag.x);
    orbit.elevation = Math.min(1.5, Math.max(-0.2, orbit.elevation + 0.005 * (ev.clientY - drag.y)));
    drag = { x: ev.clientX, y: ev.clientY };
    draw();
  });
  renderer.domElement.addEventListener("wheel", (ev) => {
    ev.preventDefault();
    orbit.distance = Math.min(300, Math.max(0.3, orbit.distance * Math.exp(0.001 * ev.deltaY)));
    draw();
  }, { passive: false });

  // ---- time plots --------------------------------------------------------------------------
  const plots = [];
  const plotHost = document.getElementById("plots");
  const sepLine = (u) => {
    if (tSep === null) return;
    const x = u.valToPos(tSep, "x", true);
    const ctx = u.ctx;
    ctx.save();
    ctx.strokeStyle = "#1f9d55";
    ctx.setLineDash([6, 4]);
    ctx.beginPath();
    ctx.moveTo(x, u.bbox.top);
    ctx.lineTo(x, u.bbox.top + u.bbox.height);
    ctx.stroke();
    ctx.restore();
  };
  const addPlot = (title, series) => {
    const present = series.filter((s) => has(s.col));
    if (present.length === 0) return;
    const rows = [col.t_s, ...present.map((s) => col[s.col].map((v) => (v === null ? null : v * (s.scale ?? 1))))];
    const scales = { x: { time: false } };
    const axes = [{ label: "time t [s]" }];
    const units = [...new Set(present.map((s) => s.unit))];
    units.forEach((unit, k) => {
      scales[unit] = { auto: true };
      axes.push({ scale: unit, label: unit, side: k === 0 ? 3 : 1, grid: { show: k === 0 } });
    });
    const opts = {
      title,
      width: 420,
      height: 190,
      scales,
      axes,
      legend: { live: true },
      cursor: { y: false, drag: { x: false, y: false }, points: { show: false } },
      series: [{ label: "t [s]" }, ...present.map((s) => ({ label: s.label, stroke: s.color, width: 1.5, scale: s.unit }))],
      hooks: { draw: [sepLine] },
    };
    const u = new uPlot(opts, rows, plotHost);
    u.over.addEventListener("click", () => {
      const t = u.posToVal(u.cursor.left, "x");
      seek(col.t_s.findIndex((v) => v >= t));
    });
    plots.push(u);
  };
  addPlot("support gaps", [
    { col: "gap_fl_m", label: "front-left", unit: "gap [mm]", scale: 1e3, color: "#0072b2" },
    { col: "gap_fr_m", label: "front-right", unit: "gap [mm]", scale: 1e3, color: "#d55e00" },
    { col: "gap_rl_m", label: "rear-left", unit: "gap [mm]", scale: 1e3, color: "#009e73" },
    { col: "gap_rr_m", label: "rear-right", unit: "gap [mm]", scale: 1e3, color: "#cc79a7" },
  ]);
  addPlot("heights", [
    { col: "cart_h_m", label: "cart", unit: "cart height [mm]", scale: 1e3, color: "#0072b2" },
    { col: "uav_h_m", label: "UAV", unit: "UAV height [m]", color: "#e69f00" },
  ]);
  addPlot("speeds", [
    { col: "cart_vx_m_s", label: "cart v_x", unit: "speed [m/s]", color: "#0072b2" },
    { col: "uav_airspeed_m_s", label: "UAV airspeed", unit: "speed [m/s]", color: "#e69f00" },
    { col: "uav_vx_m_s", label: "UAV v_x", unit: "speed [m/s]", color: "#009e73" },
  ]);

  // ---- controls and the frame loop -------------------------------------------------------------
  const slider = document.getElementById("time");
  const playBtn = document.getElementById("play");
  const speedSel = document.getElementById("speed");
  const exInput = document.getElementById("exaggeration");
  const hud = document.getElementById("hud");
  slider.max = String(n - 1);
  exInput.value = String(exaggeration);
  let frame = 0;
  let playing = false;
  let lastWall = null;
  let playT = col.t_s[0];
  const fmt = (v, d) => (Number.isFinite(v) ? v.toFixed(d) : "-");
  const updateHud = (i) => {
    const attached = val("attached", i);
    const landingPhase = i < iTd ? "approach" : attached >= 0.5 ? "captured" : "on the pads";
    const phase = !hasCart ? "UAV alone" : !hasUav ? "cart" : iTd >= 0 ? landingPhase : attached >= 0.5 ? "attached" : "separated";
    const gaps = ["gap_fl_m", "gap_fr_m", "gap_rl_m", "gap_rr_m"].map((c) => val(c, i)).filter(Number.isFinite);
    hud.textContent =
      `t = ${fmt(col.t_s[i], 3)} s   ${phase}` +
      (hasCart ? `   cart x ${fmt(val("cart_x_m", i), 2)} m, v_x ${fmt(val("cart_vx_m_s", i), 2)} m/s, min gap ${fmt(1e3 * Math.min(...gaps), 2)} mm` : "") +
      (hasUav ? `   UAV h ${fmt(val("uav_h_m", i), 2)} m, airspeed ${fmt(val("uav_airspeed_m_s", i), 2)} m/s` : "") +
      (tSep !== null ? `   separation at ${fmt(tSep, 3)} s` : "") +
      (tTd !== null ? `   touchdown at ${fmt(tTd, 3)} s` : "");
  };
  const resize = () => {
    const w = host.clientWidth || 800;
    const h = host.clientHeight || 500;
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  };
  const draw = () => {
    pose(frame);
    placeCamera();
    renderer.render(scene, camera);
    state.renderedFrame = frame;
    state.renders += 1;
  };
  const seek = (i) => {
    if (!(i >= 0)) i = n - 1;
    frame = Math.max(0, Math.min(n - 1, i));
    playT = col.t_s[frame];
    slider.value = String(frame);
    updateHud(frame);
    for (const u of plots) u.setCursor({ left: u.valToPos(col.t_s[frame], "x"), top: u.bbox.height / (2 * devicePixelRatio) });
    draw();
  };
  slider.addEventListener("input", () => seek(Number(slider.value)));
  playBtn.addEventListener("click", () => {
    playing = !playing;
    playBtn.textContent = playing ? "Pause" : "Play";
    if (playing && frame >= n - 1) seek(0);
    lastWall = null;
  });
  exInput.addEventListener("change", () => {
    const k = Number(exInput.value);
    if (Number.isFinite(k) && k >= 1 && k <= 1000) exaggeration = k;
    exInput.value = String(exaggeration);
    document.getElementById("exaggeration-note").textContent = `x${exaggeration}`;
    drawTrail();
    draw();
  });
  followBox.addEventListener("change", draw);
  targetSel.addEventListener("change", draw);
  window.addEventListener("resize", () => { resize(); draw(); });
  const tick = (wall) => {
    if (playing) {
      if (lastWall !== null) {
        playT += (Number(speedSel.value) * (wall - lastWall)) / 1000;
        let i = frame;
        while (i < n - 1 && col.t_s[i + 1] <= playT) i++;
        if (i >= n - 1) {
          playing = false;
          playBtn.textContent = "Play";
        }
        if (i !== frame) seek(i);
      }
      lastWall = wall;
    }
    requestAnimationFrame(tick);
  };
  const state = { ready: false, frames: n, renderedFrame: -1, renders: 0, seek };
  window.maglaunchViewer = state;
  document.getElementById("exaggeration-note").textContent = `x${exaggeration}`;
  resize();
  seek(0);
  state.ready = true;
  requestAnimationFrame(tick);
})();
