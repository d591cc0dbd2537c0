// eggscene's page: the scene drawn with its own program (WebGL2), the window's mouse
// bindings, and `eggscene explain` for a clicked pixel, all from the data the exporter put
// in #eggscene-data (eggscene/web/page.py). Written to mirror the Python it repeats, module
// by module, so that a reader can check one against the other: the matrices
// (geometry/transform.py), the lights each frame (shading/lights.py eye_geometry), the
// controllers (app/orbit.py, app/controllers.py), the rasteriser and the formula for one
// pixel (cpu/raster.py, cpu/reference.py, cpu/explain.py, commands/explain.py to_json).
// Numbers are float64 (JavaScript's own) wherever the Python is, float32 where it uploads.
"use strict";
(() => {
  // page.py writes a number JSON cannot hold (an infinite default) as a marked string
  const DATA = JSON.parse(document.getElementById("eggscene-data").textContent,
                          (_, v) => (typeof v === "string" && v.startsWith("\u0000")
                                     ? Number(v.slice(1)) : v));
  const NUM = DATA.numbers;
  const TAU = 2 * Math.PI;
  const BUTTONS = ["left", "middle", "right"];  // DOM MouseEvent.button 0, 1, 2
  const MAX_CAMERA_ELEVATION = 89 * Math.PI / 180;  // app/controllers.py
  const ZOOM_PER_CLICK = 0.9;
  const deg = (r) => r * 180 / Math.PI;
  const rad = (d) => d * Math.PI / 180;

  // ---- vectors and 4x4 matrices (row-major arrays of 16, column vectors) ------------------
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const mul = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                           a[0] * b[1] - a[1] * b[0]];
  const norm = (a) => Math.hypot(a[0], a[1], a[2]);
  // transform.unit: scaled by the largest component first (no over- or underflow)
  function unit(v) {
    const m = Math.max(Math.abs(v[0]), Math.abs(v[1]), Math.abs(v[2]));
    const s = [v[0] / m, v[1] / m, v[2] / m];
    return mul(s, 1 / norm(s));
  }
  // light.py _unit: the zero vector stays zero
  function unitOrZero(v) {
    const m = Math.max(Math.abs(v[0]), Math.abs(v[1]), Math.abs(v[2]));
    if (m === 0) return [0, 0, 0];
    const s = [v[0] / m, v[1] / m, v[2] / m];
    return mul(s, 1 / norm(s));
  }
  // numpy's v / |v| where |v| > 0 (reference._normalize, lights._unit)
  function normalize(v) {
    const l = norm(v);
    return l > 0 ? mul(v, 1 / l) : v.slice();
  }
  const identity = () => [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
  function mat4mul(a, b) {
    const out = new Array(16).fill(0);
    for (let r = 0; r < 4; r++)
      for (let c = 0; c < 4; c++) {
        let s = 0;
        for (let k = 0; k < 4; k++) s += a[4 * r + k] * b[4 * k + c];
        out[4 * r + c] = s;
      }
    return out;
  }
  function translate(o) {
    const m = identity();
    m[3] = o[0]; m[7] = o[1]; m[11] = o[2];
    return m;
  }
  const scale = (s) => [s[0], 0, 0, 0, 0, s[1], 0, 0, 0, 0, s[2], 0, 0, 0, 0, 1];
  function rotate(axis, angle) {
    const a = unit(axis), [x, y, z] = a, c = Math.cos(angle), s = Math.sin(angle);
    const k = [[0, -z, y], [z, 0, -x], [-y, x, 0]];
    const m = identity();
    for (let r = 0; r < 3; r++)
      for (let col = 0; col < 3; col++)
        m[4 * r + col] = c * (r === col ? 1 : 0) + s * k[r][col] + (1 - c) * a[r] * a[col];
    return m;
  }
  function lookAt(eye, target, up) {
    let f = sub(target, eye);
    if (!f.every(Number.isFinite)) f = sub(mul(target, 0.5), mul(eye, 0.5));
    f = unit(f);
    const s = unit(cross(f, unit(up))), u = cross(s, f);
    const m = identity();
    for (let c = 0; c < 3; c++) { m[c] = s[c]; m[4 + c] = u[c]; m[8 + c] = -f[c]; }
    for (let r = 0; r < 3; r++) m[4 * r + 3] = -(m[4 * r] * eye[0] + m[4 * r + 1] * eye[1] +
                                                m[4 * r + 2] * eye[2]);
    return m;
  }
  function perspective(fovY, aspect, near, far) {
    const f = Math.min(1 / Math.tan(fovY / 2), NUM.MAX_FOCAL);
    const m = new Array(16).fill(0);
    m[0] = f / aspect; m[5] = f;
    m[10] = (far + near) / (near - far); m[11] = 2 * far * near / (near - far);
    m[14] = -1;
    return m;
  }
  const rot3 = (m) => [[m[0], m[1], m[2]], [m[4], m[5], m[6]], [m[8], m[9], m[10]]];
  const apply3 = (r, v) => [dot(r[0], v), dot(r[1], v), dot(r[2], v)];
  const point4 = (m, p) => [0, 1, 2].map((r) => m[4 * r] * p[0] + m[4 * r + 1] * p[1] +
                                                m[4 * r + 2] * p[2] + m[4 * r + 3]);
  function det3(a) {
    return a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
           a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
           a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  }
  function inverse3(a) {  // null for a singular matrix
    const d = det3(a);
    if (d === 0 || !Number.isFinite(d)) return null;
    const c = (r, k) => {
      const rows = [0, 1, 2].filter((i) => i !== r), cols = [0, 1, 2].filter((i) => i !== k);
      const m = a[rows[0]][cols[0]] * a[rows[1]][cols[1]] - a[rows[0]][cols[1]] * a[rows[1]][cols[0]];
      return ((r + k) % 2 ? -1 : 1) * m;
    };
    return [0, 1, 2].map((i) => [0, 1, 2].map((j) => c(j, i) / d));
  }
  // transform.normal_matrix: the inverse transpose of the 3x3 (zero when singular, as the
  // renderer uploads it)
  function normalMatrix(mv) {
    const inv = inverse3(rot3(mv));
    if (inv === null) return [[0, 0, 0], [0, 0, 0], [0, 0, 0]];
    return [0, 1, 2].map((i) => [0, 1, 2].map((j) => inv[j][i]));
  }
  // the inverse of a view from lookAt (a rotation and a translation): (rotation, eye)
  function worldOf(view) {
    const r = rot3(view);
    const rt = [0, 1, 2].map((i) => [0, 1, 2].map((j) => r[j][i]));
    const t = [view[3], view[7], view[11]];
    return [rt, mul(apply3(rt, t), -1)];
  }
  const wrap = (a) => ((a % TAU) + TAU) % TAU;

  // ---- the scene: live state the mouse and ?set= change ------------------------------------
  const scene = DATA.scene;
  // output.encoding: srgb, IEC 61966-2-1 (scene.output.srgb_encode), for what the page draws
  // outside the program (the clear colour) and what its explained pixel stores
  const encode = (c) => scene.output.encoding !== "srgb" ? c : c.map((x) =>
    x <= NUM.SRGB_LINEAR_LIMIT ? NUM.SRGB_SLOPE * x : 1.055 * Math.max(x, 0) ** (1 / 2.4) - 0.055);
  let initial = null;  // the lights and camera `R` and Home go back to: the link's
  const state = { time: 0, paused: false, hud: "full", markers: true, pickMode: false,
                  picked: null, cameraMoved: false, error: [] };

  function orbitPosition(radius, az, el, center) {
    const ce = Math.cos(el);
    return [center[0] + radius * Math.cos(az) * ce, center[1] + radius * Math.sin(el),
            center[2] + radius * Math.sin(az) * ce];
  }
  function orbitAngles(o, time) {
    if (!o.speed) return [o.azimuth, o.elevation];
    return [o.azimuth + o.speed.azimuth * time, o.elevation + o.speed.elevation * time];
  }
  function worldPosition(light, time) {
    if (light.orbit) return orbitPosition(light.orbit.radius, ...orbitAngles(light.orbit, time),
                                          light.orbit.center);
    return light.position.slice();
  }
  // Light.travel_direction
  function travelDirection(light, here, time) {
    if (light.type === "directional" && light.direction) return unitOrZero(light.direction);
    here = here || worldPosition(light, time);
    const spot = light.spot || {};
    if (light.type === "spot" && spot.direction) return unitOrZero(spot.direction);
    if (light.type === "spot" && spot.target) return unitOrZero(sub(spot.target, here));
    const center = light.orbit ? light.orbit.center : [0, 0, 0];
    return unitOrZero(sub(center, here));
  }
  // shading/lights.py eye_geometry: (position (4), spot axis (3)), eye space
  function eyeGeometry(light, view, time) {
    const r = rot3(view);
    if (light.type === "directional") {
      return [[...normalize(apply3(r, mul(travelDirection(light, null, time), -1))), 0],
              [0, 0, 0]];
    }
    const world = worldPosition(light, time);
    const axis = light.type === "spot" ? normalize(apply3(r, travelDirection(light, null, time)))
                                       : [0, 0, 0];
    return [[...point4(view, world), 1], axis];
  }
  const enabledLights = () => scene.lights.filter((l) => l.enabled);

  function localMatrix(node, time) {
    let m = mat4mul(translate(node.position), rotate(node.rotation.axis, node.rotation.angle));
    if (node.spin) m = mat4mul(m, rotate(node.spin.axis, node.spin.speed * time));
    return mat4mul(m, scale(node.scale));
  }
  // Scene.draw_items: every node with a shape, depth first, with its world matrix
  function drawItems(time) {
    const items = [];
    const visit = (node, parent) => {
      const world = mat4mul(parent, localMatrix(node, time));
      if (node.mesh !== null) items.push({ node, model: world });
      node.children.forEach((child) => visit(child, world));
    };
    scene.objects.forEach((node) => visit(node, identity()));
    return items;
  }
  const viewMatrix = () => lookAt(scene.camera.eye, scene.camera.target, scene.camera.up);
  const size = () => scene.window.size;
  const projection = () => {
    const [w, h] = size();
    const c = scene.camera;
    return perspective(c.fov_y, w / h, c.near, c.far);
  };
  const shininess = (m) => scene.lighting.shininess_limit === null ? m.shininess
    : Math.min(m.shininess, scene.lighting.shininess_limit);

  // ---- the controllers (app/orbit.py, app/controllers.py) ----------------------------------
  // A light's orbit controller is its own `orbit`: the drag changes the angles in place.
  function orient(o, view) {
    const p = point4(view, orbitPosition(o.radius, o.azimuth, o.elevation, o.center));
    const a = o.azimuth, e = o.elevation;
    const dAz = [-Math.sin(a) * Math.cos(e), 0, Math.cos(a) * Math.cos(e)];
    const dEl = [-Math.cos(a) * Math.sin(e), Math.cos(e), -Math.sin(a) * Math.sin(e)];
    const signs = (o.signs || [1, 1]).slice();
    [dAz, dEl].forEach((tangent, axis) => {
      const t = apply3(rot3(view), tangent);
      let speed, s;
      if (p[2] < 0) {
        speed = p[axis] * t[2] - t[axis] * p[2];
        s = Math.abs(p[axis] * t[2]) + Math.abs(t[axis] * p[2]);
      } else { speed = t[axis]; s = 1; }
      if (Math.abs(speed) > 1e-9 * s) signs[axis] = Math.sign(speed);
    });
    o.signs = signs;
  }
  function dragLight(light, dx, dy) {
    const o = light.orbit, rpp = rad(light.control.degrees_per_pixel);
    const [sx, sy] = o.signs || [1, 1];
    o.azimuth = wrap(o.azimuth + sx * dx * rpp);
    o.elevation = wrap(o.elevation + sy * dy * rpp);
  }
  function upBasis(up) {  // columns (side, up, forward)
    const u = unit(up);
    let side = Math.abs(u[0]) < 0.9 ? [1, 0, 0] : [0, 0, -1];
    side = unit(sub(side, mul(u, dot(side, u))));
    const f = cross(side, u);
    return [side, u, f];
  }
  const cameraOrbit = {
    basis: null, radius: 0, azimuth: 0, elevation: 0,
    start() {  // CameraOrbit.__init__: the angles of eye - target in the frame of `up`
      const c = scene.camera;
      this.basis = upBasis(c.up);
      const off = sub(c.eye, c.target);
      const local = this.basis.map((axis) => dot(axis, off));
      this.radius = Math.hypot(...local);
      this.azimuth = wrap(Math.atan2(local[2], local[0]));
      this.elevation = Math.asin(Math.max(-1, Math.min(1, local[1] / this.radius)));
    },
    eye() {
      const l = orbitPosition(this.radius, this.azimuth, this.elevation, [0, 0, 0]);
      const [s, u, f] = this.basis;
      return add(scene.camera.target, add(add(mul(s, l[0]), mul(u, l[1])), mul(f, l[2])));
    },
    drag(dx, dy) {
      const rpp = rad(scene.camera.control.degrees_per_pixel);
      this.azimuth = wrap(this.azimuth + dx * rpp);
      const lo = Math.min(-MAX_CAMERA_ELEVATION, this.elevation);
      const hi = Math.max(MAX_CAMERA_ELEVATION, this.elevation);
      this.elevation = Math.min(Math.max(this.elevation - dy * rpp, lo), hi);
      this.apply();
    },
    pan(dx, dy) {
      const c = scene.camera;
      const perPixel = 2 * this.radius * Math.tan(c.fov_y / 2) / Math.max(size()[1], 1);
      const r = rot3(viewMatrix());
      c.target = sub(c.target, mul(add(mul(r[0], dx), mul(r[1], dy)), perPixel));
      this.apply();
    },
    closest() {
      const c = scene.camera, sphere = DATA.sphere;
      if (!sphere) return c.near;
      const half = Math.tan(c.fov_y / 2), [w, h] = size();
      const reach = c.near * Math.sqrt(1 + half * half * (1 + Math.max(w / h, 1) ** 2));
      return Math.max(c.near, norm(sub(c.target, sphere.center)) + sphere.radius + reach);
    },
    zoom(clicks) {
      const lo = Math.min(this.closest(), this.radius);
      const hi = Math.max(scene.camera.far, lo);
      this.radius = Math.min(Math.max(this.radius * ZOOM_PER_CLICK ** clicks, lo), hi);
      this.apply();
    },
    apply() { scene.camera.eye = this.eye(); state.cameraMoved = true; },
  };

  // ---- ?set=KEY=VALUE: the --set syntax, for the values a link changes ---------------------
  // The command line validates every key (config/loader.py); the page takes the ones that
  // change values, not the program: positions, orbits, camera, colours, numbers. Angles
  // are degrees, as in the file.
  const VEC = (n) => (v) => Array.isArray(v) && v.length === n && v.every(Number.isFinite);
  const COLOUR = (v) => VEC(3)(v) && v.every((x) => x >= 0);
  const NUMBER = (v) => Number.isFinite(v);
  const NONNEG = (v) => Number.isFinite(v) && v >= 0;
  const POSITIVE = (v) => Number.isFinite(v) && v > 0;
  const asIs = (v) => v, toRad = (v) => rad(v);
  function parseValue(text) {
    try { return JSON.parse(text); } catch (_) { /* YAML's plain scalars below */ }
    const t = text.trim();
    if (/^\[.*\]$/.test(t)) return t.slice(1, -1).split(",").map((x) => Number(x.trim()));
    if (t !== "" && Number.isFinite(Number(t))) return Number(t);
    return t;
  }
  function lookup(list, part, what) {
    const i = typeof part === "number" ? part : list.findIndex((x) => x.name === part);
    if (i < 0 || i >= list.length) {
      throw new Error(`no item ${JSON.stringify(part)} in ${what} (it has ${list.length}` +
                      `: ${list.map((x) => x.name).join(", ")})`);
    }
    return list[i];
  }
  const LIGHT_KEYS = {
    "color": [COLOUR, asIs, (l, v) => { l.diffuse = v.slice(); l.specular = v.slice(); }],
    "diffuse": [COLOUR, asIs, (l, v) => { l.diffuse = v; }],
    "specular": [COLOUR, asIs, (l, v) => { l.specular = v; }],
    "ambient": [COLOUR, asIs, (l, v) => { l.ambient = v; }],
    "attenuation.constant": [NONNEG, asIs, (l, v) => { l.attenuation.constant = v; }],
    "attenuation.linear": [NONNEG, asIs, (l, v) => { l.attenuation.linear = v; }],
    "attenuation.quadratic": [NONNEG, asIs, (l, v) => { l.attenuation.quadratic = v; }],
    "position": [VEC(3), asIs, (l, v) => { if (!l.position) throw new Error("the light is on an orbit"); l.position = v; }],
    "direction": [VEC(3), asIs, (l, v) => { if (!l.direction) throw new Error("the light has no direction"); l.direction = v; }],
    "orbit.radius": [POSITIVE, asIs, (l, v) => { orbitOf(l).radius = v; }],
    "orbit.azimuth": [NUMBER, toRad, (l, v) => { orbitOf(l).azimuth = v; }],
    "orbit.elevation": [NUMBER, toRad, (l, v) => { orbitOf(l).elevation = v; }],
    "orbit.center": [VEC(3), asIs, (l, v) => { orbitOf(l).center = v; }],
    "spot.cutoff": [(v) => NONNEG(v) && (v <= 90 || v === 180), toRad, (l, v) => { spotOf(l).cutoff = v; }],
    "spot.exponent": [(v) => NONNEG(v) && v <= 128, asIs, (l, v) => { spotOf(l).exponent = v; }],
  };
  function orbitOf(l) { if (!l.orbit) throw new Error("the light has no orbit"); return l.orbit; }
  function spotOf(l) { if (!l.spot) throw new Error("the light is not a spot"); return l.spot; }
  const MATERIAL_KEYS = {
    ambient: [COLOUR, asIs], diffuse: [COLOUR, asIs], specular: [COLOUR, asIs],
    emission: [COLOUR, asIs], shininess: [NONNEG, asIs],
  };
  const CAMERA_KEYS = {
    eye: [VEC(3), asIs], target: [VEC(3), asIs], up: [VEC(3), asIs],
    fov_y: [(v) => Number.isFinite(v) && v > 0 && v < 180, toRad],
    near: [POSITIVE, asIs], far: [POSITIVE, asIs],
  };
  const NODE_KEYS = {
    "position": [VEC(3), asIs, (n, v) => { n.position = v; }],
    "scale": [(v) => NUMBER(v) && v !== 0 || VEC(3)(v) && v.every((x) => x !== 0), asIs,
              (n, v) => { n.scale = Array.isArray(v) ? v : [v, v, v]; }],
    "rotation.angle": [NUMBER, toRad, (n, v) => { n.rotation.angle = v; }],
    "rotation.axis": [VEC(3), asIs, (n, v) => { n.rotation.axis = v; }],
    "spin.speed": [NUMBER, toRad, (n, v) => { if (!n.spin) throw new Error("the object has no spin"); n.spin.speed = v; }],
  };
  // (whether it changes a light or a material: the page then draws with the program that
  // has every value term, DATA.programs.values)
  function applySet(text) {
    const eq = text.indexOf("=");
    if (eq < 1) throw new Error("override must look like KEY.PATH=VALUE");
    const parts = (text.slice(0, eq).trim().match(/[^.[\]]+|\[[0-9]+\]/g) || []).map(
      (p) => /^\[?[0-9]+\]?$/.test(p) ? Number(p.replace(/[[\]]/g, "")) : p);
    const value = parseValue(text.slice(eq + 1));
    const check = (ok, convert) => {
      if (!ok(value)) throw new Error(`${JSON.stringify(value)} is not a valid value here`);
      return convert(value);
    };
    const [head, ...rest] = parts;
    if (head === "camera" && rest.length === 1 && CAMERA_KEYS[rest[0]]) {
      scene.camera[rest[0]] = check(...CAMERA_KEYS[rest[0]]);
      return false;
    }
    if (head === "window" && rest.join(".") === "background" && rest.length === 1) {
      scene.window.background = check(COLOUR, asIs); return false;
    }
    if (head === "window" && rest.join(".") === "size") {
      scene.window.size = check((v) => VEC(2)(v) && v.every((x) => Number.isInteger(x) && x >= 16 && x <= 8192), asIs);
      return false;
    }
    if (head === "lighting" && rest.join(".") === "global_ambient") {
      scene.lighting.global_ambient = check(COLOUR, asIs); return true;
    }
    if (head === "lights" && rest.length >= 2) {
      const light = lookup(scene.lights, rest[0], "lights");
      const key = LIGHT_KEYS[rest.slice(1).join(".")];
      if (key) { key[2](light, check(key[0], key[1])); return true; }
    }
    if (head === "materials" && rest.length === 2 && MATERIAL_KEYS[rest[1]]) {
      const v = check(...MATERIAL_KEYS[rest[1]]);
      let found = false;
      const visit = (node) => {
        for (const m of [node.material, node.back_material])
          if (m && m.name === rest[0]) { m[rest[1]] = v; found = true; }
        node.children.forEach(visit);
      };
      scene.objects.forEach(visit);
      if (!found && !(rest[0] in scene.materials)) throw new Error(`no material ${rest[0]}`);
      return true;
    }
    if (head === "objects" && rest.length >= 2) {
      let node = lookup(scene.objects, rest[0], "objects"), i = 1;
      while (rest[i] === "children" && i + 2 < rest.length + 1 && rest.length > i + 1) {
        node = lookup(node.children, rest[i + 1], `${node.name}.children`); i += 2;
      }
      const key = rest.slice(i).join(".");
      if (NODE_KEYS[key]) { NODE_KEYS[key][2](node, check(NODE_KEYS[key][0], NODE_KEYS[key][1])); return false; }
      if (rest[i] === "material" && rest.length === i + 2 && MATERIAL_KEYS[rest[i + 1]]) {
        node.material[rest[i + 1]] = check(...MATERIAL_KEYS[rest[i + 1]]); return true;
      }
    }
    throw new Error("the page does not take this key (it changes values: camera, lights' " +
      "places, orbits and colours, materials, objects' transforms; for the others, " +
      "export the page with eggscene export --set)");
  }
  function checkCamera() {
    const c = scene.camera;
    if (!(c.far > c.near)) throw new Error(`camera: far (${c.far}) must be greater than near (${c.near})`);
    if (norm(sub(c.eye, c.target)) === 0) throw new Error("camera: eye and target are the same point");
    if (norm(cross(unit(sub(c.eye, c.target)), unit(c.up))) <= 1e-9) throw new Error("camera: up is parallel to the view direction");
  }

  // ---- URL parameters ------------------------------------------------------------------------
  const params = new URLSearchParams(window.location.search);
  let valuesProgram = false;
  for (const text of params.getAll("set")) {
    const before = JSON.stringify(scene);
    try {
      valuesProgram = applySet(text) || valuesProgram;
      checkCamera();
    } catch (error) {
      Object.assign(scene, JSON.parse(before));
      state.error.push(`?set=${text}: ${error.message}`);
    }
  }
  if (params.get("hud") === "0") { state.hud = "off"; state.markers = false; }
  else if (Math.min(...size()) < 600) state.hud = "compact";  // app/hud.py default_hud
  if (params.has("t")) {
    const t = Number(params.get("t"));
    if (Number.isFinite(t)) { state.time = t; state.paused = true; }
    else state.error.push(`?t=${params.get("t")}: not a number of seconds`);
  }
  initial = JSON.parse(JSON.stringify({ lights: scene.lights, camera: scene.camera }));
  cameraOrbit.start();

  // ---- WebGL2 --------------------------------------------------------------------------------
  const canvas = document.getElementById("scene");
  const overlay = document.getElementById("overlay");
  const hud = document.getElementById("hud"), panel = document.getElementById("panel");
  const errorBox = document.getElementById("error");
  const dpr = window.devicePixelRatio || 1;
  function layout() {
    const [w, h] = size();
    for (const c of [canvas, overlay]) {
      c.width = w; c.height = h;  // one canvas pixel per device pixel
      c.style.width = `${w / dpr}px`; c.style.height = `${h / dpr}px`;
    }
  }
  layout();
  const gl = canvas.getContext("webgl2", {
    antialias: scene.window.samples > 0, alpha: false, depth: true, stencil: false,
    preserveDrawingBuffer: true,  // the driver (and a screenshot) reads the frame drawn
  });
  const program = DATA.programs[valuesProgram ? "values" : "scene"];
  const flat = program.key.shading === "flat";
  let lit = null;

  function showErrors() {
    errorBox.textContent = state.error.join("\n");
    errorBox.style.display = state.error.length ? "block" : "none";
  }
  function compile(type, source, stage) {
    const shader = gl.createShader(type);
    gl.shaderSource(shader, source);
    gl.compileShader(shader);
    if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) {
      throw new Error(`the ${stage} stage did not compile:\n${gl.getShaderInfoLog(shader)}`);
    }
    return shader;
  }
  function link() {
    const p = gl.createProgram();
    gl.attachShader(p, compile(gl.VERTEX_SHADER, program.vertex, "vertex"));
    gl.attachShader(p, compile(gl.FRAGMENT_SHADER, program.fragment, "fragment"));
    gl.linkProgram(p);
    if (!gl.getProgramParameter(p, gl.LINK_STATUS)) {
      throw new Error(`the program did not link:\n${gl.getProgramInfoLog(p)}`);
    }
    const locations = {};
    for (const name of program.uniforms) {
      const loc = gl.getUniformLocation(p, name);
      if (loc === null) throw new Error(`the program lacks the uniform ${name}`);
      locations[name] = loc;
    }
    // the student's function may leave any of these unread, and the driver drop it
    for (const name of ["u_back_shininess", ...program.optional_uniforms]) {
      if (!(name in locations)) locations[name] = gl.getUniformLocation(p, name);
    }
    return { program: p, locations };
  }

  function base64Bytes(text) {
    const raw = atob(text), bytes = new Uint8Array(raw.length);
    for (let i = 0; i < raw.length; i++) bytes[i] = raw.charCodeAt(i);
    return bytes.buffer;
  }
  // The float32 meshes the renderer uploads, decoded once; the explain reads them too.
  const meshes = DATA.scene.meshes.map((m) => ({
    count: m.triangles, vertices: m.vertices, closed: m.closed,
    positions: new Float32Array(base64Bytes(m.positions)),
    normals: new Float32Array(base64Bytes(m.normals)),
    indices: m.index_type === "uint16" ? new Uint16Array(base64Bytes(m.indices))
                                       : new Uint32Array(base64Bytes(m.indices)),
  }));
  function upload(mesh) {
    const vao = gl.createVertexArray();
    gl.bindVertexArray(vao);
    const attribute = (location, data) => {
      gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
      gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
      gl.enableVertexAttribArray(location);
      gl.vertexAttribPointer(location, 3, gl.FLOAT, false, 0, 0);
    };
    if (flat) {
      // unwelded: every corner carries its triangle's three corners (glsl_es.FLAT_VERTEX)
      const n = mesh.indices.length, p = mesh.positions;
      const own = new Float32Array(3 * n), corners = [0, 1, 2].map(() => new Float32Array(3 * n));
      for (let t = 0; t < n / 3; t++)
        for (let k = 0; k < 3; k++) {
          const v = mesh.indices[3 * t + k];
          for (let c = 0; c < 3; c++) {
            own[9 * t + 3 * k + c] = p[3 * v + c];
            for (let j = 0; j < 3; j++) corners[j][9 * t + 3 * k + c] = p[3 * mesh.indices[3 * t + j] + c];
          }
        }
      attribute(0, own);
      corners.forEach((data, j) => attribute(1 + j, data));
      gl.bindVertexArray(null);
      return () => { gl.bindVertexArray(vao); gl.drawArrays(gl.TRIANGLES, 0, n); };
    }
    attribute(0, mesh.positions);
    attribute(1, mesh.normals);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, gl.createBuffer());
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, mesh.indices, gl.STATIC_DRAW);
    gl.bindVertexArray(null);
    const type = mesh.indices instanceof Uint16Array ? gl.UNSIGNED_SHORT : gl.UNSIGNED_INT;
    return () => {
      gl.bindVertexArray(vao);
      gl.drawElements(gl.TRIANGLES, mesh.indices.length, type, 0);
    };
  }

  // uploads.py: every value clipped to float32's range before the cast, so a finite value
  // is never uploaded as inf
  const clip = (x) => Math.max(-NUM.FLOAT32_MAX, Math.min(NUM.FLOAT32_MAX, x));
  const f32 = (values) => new Float32Array(values.map(clip));
  const columns4 = (m) => f32([0, 1, 2, 3].flatMap((c) => [0, 1, 2, 3].map((r) => m[4 * r + c])));
  const columns3 = (m) => f32([0, 1, 2].flatMap((c) => [0, 1, 2].map((r) => m[r][c])));
  function setUniform(name, type, value) {
    const loc = lit.locations[name];
    if (loc === undefined || loc === null) return;
    if (type === "vec4") gl.uniform4fv(loc, f32(value));
    else if (type === "vec3") gl.uniform3fv(loc, f32(value));
    else gl.uniform1f(loc, clip(value));
  }
  const path = (obj, dotted) => dotted.split(".").reduce((v, k) => (v === null || v === undefined) ? null : v[k], obj);

  function eyeOutside(mesh, model, eye, margin) {  // view_bounds.eye_outside
    if (!mesh.box) {
      const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
      for (let v = 0; v < mesh.vertices; v++)
        for (let c = 0; c < 3; c++) {
          lo[c] = Math.min(lo[c], mesh.positions[3 * v + c]); hi[c] = Math.max(hi[c], mesh.positions[3 * v + c]);
        }
      mesh.box = [lo, hi];
    }
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    for (let k = 0; k < 8; k++) {
      const corner = [0, 1, 2].map((c) => mesh.box[(k >> (2 - c)) & 1][c]);
      const w = point4(model, corner);
      for (let c = 0; c < 3; c++) { lo[c] = Math.min(lo[c], w[c]); hi[c] = Math.max(hi[c], w[c]); }
    }
    return [0, 1, 2].some((c) => eye[c] < lo[c] - margin || eye[c] > hi[c] + margin);
  }

  // ---- the lights' markers, in 3-D as the window draws them (gl/overlays.py) ---------------
  // Depth-tested against the scene: what the objects hide drawn first as the shape's edges
  // only (WebGL2 has no polygon mode, so as lines), then the visible part filled over it.
  const MARKERS = DATA.markers;
  let markerGl = null;
  function markerSetup() {
    const p = gl.createProgram();
    gl.attachShader(p, compile(gl.VERTEX_SHADER, MARKERS.vertex, "marker vertex"));
    gl.attachShader(p, compile(gl.FRAGMENT_SHADER, MARKERS.fragment, "marker fragment"));
    gl.linkProgram(p);
    if (!gl.getProgramParameter(p, gl.LINK_STATUS)) {
      throw new Error(`the markers' program did not link:\n${gl.getProgramInfoLog(p)}`);
    }
    const locations = {};
    for (const name of MARKERS.uniforms) {  // arrays' first elements: one marker a draw
      locations[name] = gl.getUniformLocation(p, name);
    }
    const shapes = {};
    for (const [type, shape] of Object.entries(MARKERS.shapes)) {
      const vao = gl.createVertexArray();
      gl.bindVertexArray(vao);
      gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
      gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(shape.positions), gl.STATIC_DRAW);
      gl.enableVertexAttribArray(0);
      gl.vertexAttribPointer(0, 3, gl.FLOAT, false, 0, 0);
      const triangles = gl.createBuffer(), edges = gl.createBuffer();
      gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, edges);
      gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, new Uint16Array(shape.edges), gl.STATIC_DRAW);
      gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, triangles);
      gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, new Uint16Array(shape.triangles), gl.STATIC_DRAW);
      gl.bindVertexArray(null);
      shapes[type] = { vao, triangles, edges, triangleCount: shape.triangles.length, edgeCount: shape.edges.length };
    }
    return { program: p, locations, shapes };
  }
  function markerFrame(z) {  // overlay_shapes.frame: rows of the marker -> world rotation
    const [zx, zy, zz] = z;
    let [xx, xy, xz] = Math.abs(zy) < 0.9 ? [zz, 0, -zx] : [0, -zz, zy];
    const length = Math.sqrt(xx * xx + xy * xy + xz * xz);
    xx /= length; xy /= length; xz /= length;
    const [yx, yy, yz] = [zy * xz - zz * xy, zz * xx - zx * xz, zx * xy - zy * xx];
    return [[xx, yx, zx], [xy, yy, zy], [xz, yz, zz]];
  }
  const I3 = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
  function placement(light, eye, scale) {  // overlay_shapes.placement
    if (light.type === "point") {
      const center = worldPosition(light, state.time);
      return [center, I3, scale * Math.max(norm(sub(center, eye)), 1e-6)];
    }
    const direction = travelDirection(light, null, state.time);  // world space, unit
    if (light.type === "directional" && !light.orbit) {
      if (!DATA.sphere) return null;
      const tip = sub(DATA.sphere.center, mul(direction, DATA.sphere.radius * MARKERS.outside));
      const size = scale * Math.max(norm(sub(tip, eye)), 1e-6);
      return [sub(tip, mul(direction, MARKERS.arrow_length * size)), markerFrame(direction), size];
    }
    const center = worldPosition(light, state.time);
    return [center, markerFrame(direction), scale * Math.max(norm(sub(center, eye)), 1e-6)];
  }
  function inView(center, view, proj) {  // overlay_shapes.in_view
    let [x, y, z] = point4(view, center);
    const depth = Math.max(Math.abs(z), 1e-6);
    let reach = Math.max(Math.abs(proj[0] * x), Math.abs(proj[5] * y)) / depth;
    if (z < 0 && reach <= 1 - MARKERS.inset) return center;
    if (reach === 0) { x = 0; y = depth / proj[5]; reach = 1; }
    const k = (1 - MARKERS.inset) / reach;
    const [r, eye] = worldOf(view);
    return add(apply3(r, [x * k, y * k, -depth]), eye);
  }
  function markerColor(light) {  // overlay_shapes.marker_color
    let c = light.diffuse.slice();
    const top = Math.max(...c);
    c = top <= 0 ? [0.5, 0.5, 0.5] : c.map((v) => Math.min(Math.max(v / top, 0), 1));
    return light.enabled ? c : c.map((v) => v / 3);
  }
  function drawMarkers(view, proj) {  // overlays.draw_markers
    const [, eye] = worldOf(view);
    const scale = MARKERS.size * 2 * Math.tan(scene.camera.fov_y / 2);
    const placed = [];
    for (const light of scene.lights) {
      const at = placement(light, eye, scale);
      if (at === null) continue;
      const seen = inView(at[0], view, proj);
      const size = at[2] * norm(sub(seen, eye)) / Math.max(norm(sub(at[0], eye)), 1e-9);
      placed.push([light, seen, at[1], size]);
    }
    const m = markerGl, loc = m.locations;
    gl.useProgram(m.program);
    gl.disable(gl.CULL_FACE);
    gl.enable(gl.DEPTH_TEST);
    gl.uniformMatrix4fv(loc.u_view_projection, false, columns4(mat4mul(proj, view)));
    gl.uniform3fv(loc.u_eye, f32(eye));
    const each = (fill) => {
      for (const [light, center, rotation, size] of placed) {
        const shape = m.shapes[light.type];
        // instance 0 of the window's instanced program: (centre, size), frame, (colour, shading)
        gl.uniform4fv(loc.u_center, f32([...center, size]));
        gl.uniformMatrix3fv(loc.u_frame, false, columns3(rotation));
        gl.uniform4fv(loc.u_color, f32([...markerColor(light), light.type === "point" ? 0 : 1]));
        gl.bindVertexArray(shape.vao);
        if (fill) gl.drawElements(gl.TRIANGLES, shape.triangleCount, gl.UNSIGNED_SHORT, 0);
        else {
          gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, shape.edges);
          gl.drawElements(gl.LINES, shape.edgeCount, gl.UNSIGNED_SHORT, 0);
          gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, shape.triangles);
        }
      }
    };
    gl.depthMask(false); gl.depthFunc(gl.GREATER);  // the hidden parts, as edges
    each(false);
    gl.depthMask(true); gl.depthFunc(gl.LEQUAL);    // the visible parts, filled
    each(true);
    gl.bindVertexArray(null);
    gl.depthFunc(gl.LESS);
  }

  let draws = null;
  const frameTimes = [];
  // when each of the last frames was drawn and how many motion events it took in (what a
  // driver measures a real drag's frame time from: window.eggscene.frameLog)
  const frameLog = [];
  let motions = 0;
  function draw() {
    const start = performance.now();
    const [w, h] = size();
    const view = viewMatrix();
    gl.viewport(0, 0, w, h);
    const bg = encode(scene.window.background);  // a colour of the picture: encoded too
    gl.clearColor(bg[0], bg[1], bg[2], 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LESS);
    gl.cullFace(gl.BACK);
    const p = projection();
    // view_bounds.plane_reach: how far the near plane's corners are from the eye
    const reach = scene.camera.near * Math.sqrt(1 + 1 / p[5] ** 2 + 1 / p[0] ** 2);
    const [, eye] = worldOf(view);
    gl.useProgram(lit.program);
    gl.uniformMatrix4fv(lit.locations.u_projection, false, columns4(projection()));
    setUniform("u_global_ambient", "vec3", scene.lighting.global_ambient);
    enabledLights().forEach((light, i) => {
      const [position, axis] = eyeGeometry(light, view, state.time);
      for (const m of program.lights) {
        let value;
        if (m.source === null) value = m.name === "position" ? position : axis;
        else {
          value = path(light, m.source);
          if (value === null) value = m.default;
          if (m.convert) value = Math[m.convert](value);
        }
        setUniform(m.uniform.replace("{i}", i), m.type, value);
      }
    });
    for (const item of drawItems(state.time)) {
      const mv = mat4mul(view, item.model);
      gl.frontFace(det3(rot3(mv)) < 0 ? gl.CW : gl.CCW);  // a mirror turns the winding
      // As the renderer: a closed mesh seen from outside its box has its back faces hidden
      // behind its front ones, so culling them changes no pixel and halves the work.
      if (meshes[item.node.mesh].closed && eyeOutside(meshes[item.node.mesh], item.model, eye, reach)) {
        gl.enable(gl.CULL_FACE);
      } else gl.disable(gl.CULL_FACE);
      gl.uniformMatrix4fv(lit.locations.u_model_view, false, columns4(mv));
      if (lit.locations.u_normal_matrix) {
        gl.uniformMatrix3fv(lit.locations.u_normal_matrix, false, columns3(normalMatrix(mv)));
      }
      const sides = [["u_", item.node.material]];
      if (program.key.two_sided) sides.push(["u_back_", item.node.back_material || item.node.material]);
      for (const [prefix, material] of sides) {
        for (const [name, field] of DATA.material_uniforms) setUniform(prefix + name, "vec3", material[field]);
        setUniform(`${prefix}shininess`, "float", shininess(material));
      }
      draws[item.node.mesh]();
    }
    if (state.markers) drawMarkers(view, p);
    frameTimes.push(performance.now() - start);
    if (frameTimes.length > 120) frameTimes.shift();
    drawOverlay(view);
    frameLog.push({ start, end: performance.now(), motions });
    if (frameLog.length > 2000) frameLog.shift();
    motions = 0;
    document.body.dataset.frame = String(Number(document.body.dataset.frame) + 1);
  }

  // ---- the HUD and the pick's cross (HTML and a 2-D canvas over the scene's, never in it) ----
  function project(world, view) {
    const [w, h] = size();
    const e = point4(view, world);
    const p = projection();
    const cw = p[14] * e[2];
    if (cw <= 0) return null;
    return [(p[0] * e[0] / cw + 1) * w / 2, (1 - p[5] * e[1] / cw) * h / 2];
  }
  // The 2-D canvas and the HUD's text are touched only when what they show changes: a
  // touched canvas or element is painted and composited again with the frame.
  let crossShown = null, hudShown = null;
  function drawOverlay(view) {
    const cross = state.markers && state.picked ? state.picked.pixel.join(",") : "";
    if (cross !== crossShown) {
      crossShown = cross;
      const ctx = overlay.getContext("2d");
      ctx.clearRect(0, 0, overlay.width, overlay.height);
      if (cross) {
        const [x, y] = state.picked.pixel;
        ctx.strokeStyle = "#fff";
        ctx.beginPath();
        ctx.moveTo(x + 0.5 - 8 * dpr, y + 0.5); ctx.lineTo(x + 0.5 + 8 * dpr, y + 0.5);
        ctx.moveTo(x + 0.5, y + 0.5 - 8 * dpr); ctx.lineTo(x + 0.5, y + 0.5 + 8 * dpr);
        ctx.stroke();
      }
    }
    hud.style.display = state.hud === "off" ? "none" : "block";
    if (state.hud === "off") return;
    const lines = [scene.title];
    if (scene.lighting.function) lines.push(`per-light term: the student's light_term (${scene.lighting.function})`);
    const bound = scene.lights.filter((l) => l.control && l.orbit);
    for (const l of bound) {
      const el = deg(l.orbit.elevation), shown = el > 180 ? el - 360 : el;
      lines.push(`${l.control.button} drag: ${l.name} light  az ${deg(l.orbit.azimuth).toFixed(1)}` +
                 `  el ${shown.toFixed(1)}`);
    }
    if (state.hud === "full") {
      if (scene.camera.control) {
        lines.push(`${scene.camera.control.button} drag: camera, Shift+${scene.camera.control.button}: pan, scroll: zoom`);
      }
      if (!bound.length) lines.push("no light has a mouse binding");
      lines.push(`t = ${state.time.toFixed(2)} s${state.paused ? " (paused)" : ""}   Space: pause  H: HUD  L: markers`);
      lines.push("Ctrl+click (or E, then click): explain   R: reset   Home: camera");
      const mean = frameTimes.reduce((a, b) => a + b, 0) / Math.max(frameTimes.length, 1);
      lines.push(`${program.key.shading} shading, ${program.key.num_lights} lights; frame ${mean.toFixed(1)} ms (CPU side)`);
    }
    const text = lines.join("\n");
    if (text !== hudShown) { hud.textContent = text; hudShown = text; }
  }

  // ---- explain one pixel (cpu/raster.py, cpu/reference.py, cpu/explain.py) -----------------
  // Every enabled light in eye space, as reference.eye_lights gives them.
  function eyeLights(view, time) {
    return enabledLights().map((light) => {
      const [position, axis] = eyeGeometry(light, view, time);
      const spot = light.type === "spot" ? light.spot : null;
      return { light, position: position.slice(0, 3), w: position[3],
               spotDirection: spot ? axis : null, cutoff: spot ? spot.cutoff : Math.PI,
               exponent: spot ? spot.exponent : 0 };
    });
  }
  function spotFactor(el, l) {
    if (el.spotDirection === null || el.cutoff >= Math.PI) return 1;
    const c = -dot(l, el.spotDirection);
    return c >= Math.cos(el.cutoff) ? Math.pow(Math.min(Math.max(c, 0), 1), el.exponent) : 0;
  }
  const times = (a, b) => [a[0] * b[0], a[1] * b[1], a[2] * b[2]];
  // reference.shade_terms at one point
  function shadeTerms(p, normal, material, lights) {
    const lighting = scene.lighting;
    const n = normalize(normal);
    const ka = material.ambient, kd = material.diffuse, ks = material.specular;
    const ke = material.emission, shine = shininess(material);
    const v = lighting.viewer === "local" ? normalize(mul(p, -1)) : [0, 0, 1];
    const globalAmbient = times(ka, lighting.global_ambient);
    let color = add(ke, globalAmbient);
    const parts = lights.map((el) => {
      let l, d;
      if (el.w === 0) { l = el.position.slice(); d = 0; }
      else {
        const toLight = sub(el.position, p);
        d = norm(toLight);
        l = mul(toLight, 1 / (d > 0 ? d : 1));
      }
      const a = el.light.attenuation;
      const att = 1 / Math.max(a.constant + a.linear * d + a.quadratic * d * d,
                               NUM.MIN_ATTENUATION_DENOMINATOR);
      const spot = spotFactor(el, l);
      const nDotL = dot(n, l);
      let reflected, s;
      if (lighting.model === "phong") { reflected = sub(mul(n, 2 * nDotL), l); s = dot(reflected, v); }
      else { reflected = normalize(add(l, v)); s = dot(n, reflected); }
      const spec = nDotL > 0 ? Math.pow(Math.max(s, 0), shine) : 0;
      let ambient = mul(times(ka, el.light.ambient), spot);
      if (lighting.attenuate_ambient) ambient = mul(ambient, att);
      const diffuse = mul(times(kd, el.light.diffuse), Math.max(nDotL, 0) * 1).map((x) => att * spot * x);
      const specular = mul(times(ks, el.light.specular), spec).map((x) => att * spot * x);
      color = add(color, ambient);
      color = add(color, add(diffuse, specular));
      return { light: el.light, toLight: l, distance: d, attenuation: att, spot, nDotL,
               reflected, s, specularFactor: spec, ambient, diffuse, specular };
    });
    return { point: p, normal: n, view: v, emission: ke.slice(), globalAmbient, parts, sum: color };
  }
  const clamp01 = (c) => c.map((x) => Math.min(Math.max(x, 0), 1));
  // output.exposure before the clamp; output.encoding after it (scene.output, cpu.formula.encode)
  const exposed = (c) => c.map((x) => x * 2 ** scene.output.exposure);
  function toSample(t, view) {  // explain._sample: into world space
    const [r, eye] = worldOf(view);
    return {
      point: add(apply3(r, t.point), eye), normal: apply3(r, t.normal), view: apply3(r, t.view),
      emission: t.emission, global_ambient: t.globalAmbient, sum: t.sum,
      clamped: clamp01(exposed(t.sum)),
      parts: t.parts.map((q) => ({ ...q, toLight: apply3(r, q.toLight), reflected: apply3(r, q.reflected),
                                   distance: q.light.type === "directional" ? null : q.distance })),
    };
  }
  function mix(vertices, weights, pointEye, normalEye, view) {  // explain._mix (gouraud)
    const [r, eye] = worldOf(view);
    const blend = (values) => {
      if (values.some((x) => x === null)) return null;
      if (typeof values[0] === "number") return values.reduce((a, x, i) => a + weights[i] * x, 0);
      return values.reduce((a, x, i) => add(a, mul(x, weights[i])), [0, 0, 0]);
    };
    const fields = ["toLight", "distance", "attenuation", "spot", "nDotL", "reflected", "s",
                    "specularFactor", "ambient", "diffuse", "specular"];
    const parts = vertices[0].parts.map((first, j) => {
      const out = { light: first.light };
      for (const f of fields) out[f] = blend(vertices.map((v) => v.parts[j][f]));
      return out;
    });
    return {
      point: add(apply3(r, pointEye), eye), normal: normalize(apply3(r, normalEye)),
      view: blend(vertices.map((v) => v.view)), parts, emission: vertices[0].emission,
      global_ambient: vertices[0].global_ambient, sum: blend(vertices.map((v) => v.sum)),
      clamped: blend(vertices.map((v) => v.clamped)),
    };
  }
  // reference.draw's meshes in eye space and raster.rasterize over the pixels of `box`
  // (x0, y0, x1, y1 in window coordinates, bottom row 0)
  function rasterAround(view, proj, items, box) {
    const [width, height] = size();
    const all = [];
    items.forEach((item, index) => {
      const mesh = meshes[item.node.mesh];
      const mv = mat4mul(view, item.model);
      const nm = normalMatrix(mv);
      const eyeP = new Float64Array(3 * mesh.vertices), eyeN = new Float64Array(3 * mesh.vertices);
      const win = new Float64Array(3 * mesh.vertices), w = new Float64Array(mesh.vertices);
      for (let v = 0; v < mesh.vertices; v++) {
        const p = [mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]];
        const q = [mesh.normals[3 * v], mesh.normals[3 * v + 1], mesh.normals[3 * v + 2]];
        const e = point4(mv, p);
        const ne = apply3(nm, q);
        for (let c = 0; c < 3; c++) { eyeP[3 * v + c] = e[c]; eyeN[3 * v + c] = ne[c]; }
        const clip4 = [0, 1, 2, 3].map((r) => proj[4 * r] * e[0] + proj[4 * r + 1] * e[1] +
                                           proj[4 * r + 2] * e[2] + proj[4 * r + 3]);
        w[v] = clip4[3];
        const cw = clip4[3] > 0 ? clip4[3] : 1;
        win[3 * v] = (clip4[0] / cw + 1) * (width / 2);
        win[3 * v + 1] = (clip4[1] / cw + 1) * (height / 2);
        win[3 * v + 2] = (clip4[2] / cw + 1) / 2;
      }
      all.push({ index, item, mesh, eyeP, eyeN, win, w });
    });
    const [x0, y0, x1, y1] = box, bw = x1 - x0, bh = y1 - y0;
    const best = new Array(bw * bh).fill(null);
    for (const obj of all) {
      const { mesh, win, w } = obj, idx = mesh.indices;
      for (let t = 0; t < mesh.count; t++) {
        const c = [idx[3 * t], idx[3 * t + 1], idx[3 * t + 2]];
        if (!(w[c[0]] > 0 && w[c[1]] > 0 && w[c[2]] > 0)) continue;
        const x = c.map((v) => win[3 * v]), y = c.map((v) => win[3 * v + 1]), z = c.map((v) => win[3 * v + 2]);
        const area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
        if (!(Math.abs(area) > 1e-12)) continue;
        const ix0 = Math.min(Math.max(Math.ceil(Math.min(...x) - 0.5), x0), x1);
        const ix1 = Math.min(Math.max(Math.floor(Math.max(...x) - 0.5), x0 - 1), x1 - 1);
        const iy0 = Math.min(Math.max(Math.ceil(Math.min(...y) - 0.5), y0), y1);
        const iy1 = Math.min(Math.max(Math.floor(Math.max(...y) - 0.5), y0 - 1), y1 - 1);
        if (ix1 < ix0 || iy1 < iy0) continue;
        const edge = [0, 1, 2].map((i) => Math.hypot(x[(i + 2) % 3] - x[(i + 1) % 3], y[(i + 2) % 3] - y[(i + 1) % 3]));
        for (let py = iy0; py <= iy1; py++)
          for (let px = ix0; px <= ix1; px++) {
            const cx = px + 0.5, cy = py + 0.5;
            const b = [0, 1, 2].map((i) => {
              const j = (i + 1) % 3, m = (i + 2) % 3;
              return ((x[m] - x[j]) * (cy - y[j]) - (y[m] - y[j]) * (cx - x[j])) / area;
            });
            const depth = b[0] * z[0] + b[1] * z[1] + b[2] * z[2];
            if (!(b[0] >= 0 && b[1] >= 0 && b[2] >= 0 && depth >= 0 && depth <= 1)) continue;
            const k = (py - y0) * bw + (px - x0);
            if (best[k] !== null && !(depth < best[k].depth)) continue;  // GL_LESS, draw order
            const q = b.map((bi, i) => bi / w[c[i]]), qs = q[0] + q[1] + q[2];
            best[k] = { obj, triangle: t, corners: c, depth, weights: q.map((qi) => qi / qs),
                        edgeDistance: Math.min(...b.map((bi, i) => bi * (Math.abs(area) / edge[i]))) };
          }
      }
    }
    return best;
  }
  function eyePoint(f) {
    const p = f.obj.eyeP, c = f.corners, out = [0, 0, 0];
    for (let i = 0; i < 3; i++) for (let k = 0; k < 3; k++) out[k] += f.weights[i] * p[3 * c[i] + k];
    return out;
  }
  const corner = (array, v) => [array[3 * v], array[3 * v + 1], array[3 * v + 2]];
  const roundHalfEven = (x) => {
    const r = Math.round(x);
    return Math.abs(x % 1) === 0.5 ? 2 * Math.round(x / 2) : r;
  };
  const rgb8 = (c) => clamp01(encode(c)).map((x) => roundHalfEven(x * 255));
  // What covers the pixels around a picked one depends on the camera, the objects (the
  // animation time) and the size, not on the lights: a light's drag explains the point again
  // each motion event with the fragments rasterised once (every vertex moved into eye space
  // and every triangle tested, tens of ms of the frame for the shipped egg's 32,256).
  let rasterMemo = null;
  function rasterCached(view, proj, items, box) {
    const key = JSON.stringify([view, proj, state.time, box, size()]);
    if (rasterMemo === null || rasterMemo.key !== key) {
      rasterMemo = { key, frags: rasterAround(view, proj, items, box) };
    }
    return rasterMemo.frags;
  }
  // explain.explain for one pixel (x, y: image pixels, top-left origin) of the live scene
  function explain(x, y, read = true) {
    const [width, height] = size();
    const view = viewMatrix(), proj = projection(), items = drawItems(state.time);
    const reach = NUM.INTERIOR_REACH, margin = reach + 1, row = height - 1 - y;
    const box = [Math.max(x - margin, 0), Math.max(row - margin, 0),
                 Math.min(x + margin + 1, width), Math.min(row + margin + 1, height)];
    const frags = rasterCached(view, proj, items, box);
    const bw = box[2] - box[0];
    const at = (px, py) => frags[(py - box[1]) * bw + (px - box[0])];
    const background = scene.window.background.slice();
    const out = { pixel: [x, y], size: [width, height] };
    const f = at(x, row);
    if (!f) {
      Object.assign(out, { object: null, point: null, normal: null, view: null, lights: [],
                           background, color: background, rgb8: rgb8(background) });
      return finish(out, read);
    }
    // reference.interior_mask at this pixel, inside the box (edge padding at its border)
    const inBox = (px, py) => px >= box[0] && px < box[2] && py >= box[1] && py < box[3];
    const itemAt = (px, py) => { const g = inBox(px, py) ? at(px, py) : null; return g ? g.obj.index : -1; };
    const zAt = (px, py) => {
      const cx = Math.min(Math.max(px, box[0]), box[2] - 1), cy = Math.min(Math.max(py, box[1]), box[3] - 1);
      const g = at(cx, cy);
      return g ? -eyePoint(g)[2] : 0;
    };
    const footprint = 2 * Math.tan(scene.camera.fov_y / 2) / height;
    // image rows run downwards, window rows upwards: a neighbour dy below in the image is -dy here
    let interior = true;
    for (let dy = -1; dy <= 1; dy++)
      for (let dx = -1; dx <= 1; dx++) if (itemAt(x + dx, row - dy) !== f.obj.index) interior = false;
    const jump = (px, py) => {
      const z = zAt(px, py), limit = footprint * z;
      return [[0, 1], [1, 0], [1, 1], [1, -1]].some(([dy, dx]) =>
        Math.abs(zAt(px - dx, py + dy) - 2 * z + zAt(px + dx, py - dy)) > limit);
    };
    for (let dy = -1; dy <= 1 && interior; dy++)
      for (let dx = -1; dx <= 1; dx++) {
        if (inBox(x + dx, row - dy) && jump(x + dx, row - dy)) { interior = false; break; }
      }
    const lighting = scene.lighting, node = f.obj.item.node, c = f.corners, obj = f.obj;
    const mirrored = det3(rot3(mat4mul(view, obj.item.model))) < 0;
    const [a, b, cc] = c.map((v) => corner(obj.eyeP, v));
    const crossed = cross(sub(b, a), sub(cc, a));
    const ccw = dot(crossed, mul(a, -1)) > 0;
    const face = mirrored ? mul(crossed, -1) : crossed;
    const front = (ccw !== mirrored) || !lighting.two_sided;
    const material = front ? node.material : (node.back_material || node.material);
    const sign = front ? 1 : -1;
    const lights = eyeLights(view, state.time);
    const point = eyePoint(f);
    const normalAt = () => {
      const out3 = [0, 0, 0];
      for (let i = 0; i < 3; i++) for (let k = 0; k < 3; k++) out3[k] += f.weights[i] * obj.eyeN[3 * c[i] + k];
      return out3;
    };
    let sample, vertices = null;
    if (lighting.shading === "gouraud") {
      vertices = c.map((v, i) => ({ ...toSample(shadeTerms(corner(obj.eyeP, v), mul(corner(obj.eyeN, v), sign),
                                                           material, lights), view), weight: f.weights[i] }));
      sample = mix(vertices, f.weights, point, mul(normalAt(), sign), view);
    } else if (lighting.shading === "phong") {
      sample = toSample(shadeTerms(point, mul(normalAt(), sign), material, lights), view);
    } else {
      sample = toSample(shadeTerms(mul(add(add(a, b), cc), 1 / 3), mul(face, sign), material, lights), view);
    }
    const model = lighting.model;
    const sampleJson = (s) => ({
      point: s.point, normal: s.normal, view: s.view,
      lights: s.parts.map((q) => ({
        name: q.light.name, type: q.light.type, L: q.toLight, distance: q.distance,
        attenuation: q.attenuation,
        attenuation_coefficients: { ...q.light.attenuation },
        spot: q.spot, n_dot_l: q.nDotL, [model === "phong" ? "R" : "H"]: q.reflected,
        [model === "phong" ? "r_dot_v" : "n_dot_h"]: q.s, specular_factor: q.specularFactor,
        ambient: q.ambient, diffuse: q.diffuse, specular: q.specular,
      })),
      emission: s.emission, global_ambient: s.global_ambient, sum: s.sum, clamped: s.clamped,
    });
    Object.assign(out, {
      object: node.name, shading: lighting.shading, model, viewer: lighting.viewer, front,
      interior, edge_distance: f.edgeDistance, weights: f.weights, ...sampleJson(sample),
    });
    if (vertices) out.vertices = vertices.map((v) => ({ weight: v.weight, ...sampleJson(v) }));
    out.color = sample.clamped;
    out.rgb8 = rgb8(sample.clamped);
    out._material = material;
    return finish(out, read);
  }
  // the page's own pixel, as `explain` gives the GPU's beside it; without `read` (a drag's
  // refresh of a panel that does not show it) null, as explain --json without a GPU: a
  // read-back per motion event would wait for the GPU to finish the last frame each time
  function finish(out, read) {
    out.encoding = scene.output.encoding;
    out.encoded = encode(out.color);
    if (!read) {
      out.gpu_rgb8 = null; out.difference = null;
      if (scene.lighting.function) out.function = scene.lighting.function;
      return out;
    }
    const px = new Uint8Array(4);
    gl.readPixels(out.pixel[0], size()[1] - 1 - out.pixel[1], 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
    out.gpu_rgb8 = [px[0], px[1], px[2]];
    // as explain --json: the terms are the built-in formula's, the pixel the student's
    // light_term's (the page names the file only, not the exporter's folders)
    if (scene.lighting.function) out.function = scene.lighting.function;
    out.difference = out.gpu_rgb8.map((g, i) => g - out.rgb8[i]);
    return out;
  }
  const publicJson = (e) => { const { _material, ...rest } = e; return rest; };

  // commands/explain.py's number and vector (%.4g), for the panel
  function g4(x) {
    if (x === null) return "None";
    if (x === 0) return "0";
    const e = Math.floor(Math.log10(Math.abs(x)));
    if (e < -4 || e >= 4) {
      const [m, p] = x.toExponential(3).split("e");
      return `${m.replace(/\.?0+$/, "")}e${p[0] === "-" ? "-" : "+"}${p.replace(/^[-+]/, "").padStart(2, "0")}`;
    }
    return String(Number(x.toPrecision(4)));
  }
  const v4 = (a) => `(${a.map(g4).join(", ")})`;
  function panelLines(e) {  // app/panel.py panel_lines
    const lighting = scene.lighting;
    const lines = [`${e.object} at pixel ${e.pixel[0]},${e.pixel[1]}, ${e.front ? "front" : "back face (-N, back material)"}; ` +
                   `shading ${lighting.shading}, model ${lighting.model}, viewer ${lighting.viewer}`,
                   `P = ${v4(e.point)}  N = ${v4(e.normal)}`, `V = ${v4(e.view)}`];
    if (e.vertices) lines.push("gouraud: the vertices' terms interpolated with the pixel's weights");
    const [sName, power, rKey] = lighting.model === "phong" ? ["R.V", "(R.V)^n", "r_dot_v"] : ["N.H", "(N.H)^n", "n_dot_h"];
    for (const q of e.lights) {
      const where = q.distance === null ? "d = inf" : `d = ${g4(q.distance)}`;
      const spot = q.type === "spot" ? `  spot = ${g4(q.spot)}` : "";
      lines.push(`${q.name} (${q.type}): L = ${v4(q.L)}  ${where}  att = ${g4(q.attenuation)}${spot}`);
      lines.push(`  N.L = ${g4(q.n_dot_l)}  ${sName} = ${g4(q[rKey])}  ${power} = ${g4(q.specular_factor)}`);
      lines.push(`  ambient = ${v4(q.ambient)}  diffuse = ${v4(q.diffuse)}`);
      lines.push(`  specular = ${v4(q.specular)}`);
    }
    if (!e.lights.length) lines.push("no enabled light");
    lines.push(`ke = ${v4(e.emission)}  ka*Ga = ${v4(e.global_ambient)}`);
    lines.push(`I = ${v4(e.sum)}  clamped ${v4(e.color)}  8-bit (${e.rgb8.join(", ")})`);
    if (e.function && e.gpu_rgb8) {  // commands/explain.py's line for a scene with lighting.function
      lines.push(`the terms above are the built-in formula's; student's light_term (${e.function}) ` +
                 `on the GPU: (${e.gpu_rgb8.join(", ")}), student - reference = (${e.difference.join(", ")}) levels`);
    }
    lines.push("Esc or a click on the background clears");
    return lines;
  }
  function pick(x, y, read = true) {
    const e = explain(x, y, read);
    document.getElementById("explain-json").textContent = JSON.stringify([publicJson(e)], null, 2);
    state.picked = e.object === null ? null : e;
    panel.textContent = state.picked ? panelLines(e).join("\n") : "";
    panel.style.display = state.picked ? "block" : "none";
    return publicJson(e);
  }
  function refreshPick() {  // the picked pixel explained again after a drag, as the window's panel
    // the student's value is the panel's line of a function scene: read there only
    if (state.picked) pick(...state.picked.pixel, Boolean(scene.lighting.function));
  }

  // ---- the frame loop and the events ---------------------------------------------------------
  let dirty = true, last = null;
  const animated = () => drawItemsSpin() || scene.lights.some((l) => l.enabled && l.orbit && l.orbit.speed);
  function drawItemsSpin() {
    const spins = (n) => n.spin !== null || n.children.some(spins);
    return scene.objects.some(spins);
  }
  function frame(now) {
    if (last !== null && !state.paused && animated()) { state.time += (now - last) / 1000; dirty = true; }
    last = now;
    if (dirty) { draw(); dirty = false; }
    requestAnimationFrame(frame);
  }
  const redraw = () => { dirty = true; };

  const bindings = {};
  for (const l of scene.lights) if (l.control && l.orbit) bindings[l.control.button] = { light: l };
  if (scene.camera.control) bindings[scene.camera.control.button] = { camera: true };
  const held = new Set();
  let pointer = null;
  const devicePoint = (event) => {
    const r = canvas.getBoundingClientRect();
    return [(event.clientX - r.left) * dpr, (event.clientY - r.top) * dpr];
  };
  canvas.addEventListener("contextmenu", (event) => event.preventDefault());
  canvas.addEventListener("pointerdown", (event) => {
    const [x, y] = devicePoint(event);
    if ((event.ctrlKey || state.pickMode) && event.button === 0) {
      state.pickMode = false;
      const [w, h] = size();
      const px = Math.floor(x), py = Math.floor(y);
      if (px >= 0 && py >= 0 && px < w && py < h) pick(px, py);
      redraw();
      return;
    }
    const button = BUTTONS[event.button];
    const binding = bindings[button];
    if (binding && binding.light) orient(binding.light.orbit, viewMatrix());
    held.add(button);
    pointer = [x, y];
    canvas.setPointerCapture(event.pointerId);
    event.preventDefault();
  });
  canvas.addEventListener("pointermove", (event) => {
    if (pointer === null) return;
    motions += 1;
    const [x, y] = devicePoint(event);
    const dx = x - pointer[0], dy = -(y - pointer[1]);  // y up, as pyglet's
    pointer = [x, y];
    if (!dx && !dy) return;
    if (moveBy(dx, dy, event.shiftKey)) { refreshPick(); redraw(); }
  });
  function moveBy(dx, dy, shift) {  // input.InputMap.drag
    let moved = false;
    for (const button of held) {
      const binding = bindings[button];
      if (!binding) continue;
      if (binding.light) dragLight(binding.light, dx, dy);
      else if (shift) cameraOrbit.pan(dx, dy);
      else cameraOrbit.drag(dx, dy);
      moved = true;
    }
    return moved;
  }
  const release = (event) => { held.delete(BUTTONS[event.button]); if (!held.size) pointer = null; };
  canvas.addEventListener("pointerup", release);
  canvas.addEventListener("pointercancel", release);
  canvas.addEventListener("wheel", (event) => {
    if (!scene.camera.control || !event.deltaY) return;
    event.preventDefault();
    cameraOrbit.zoom(-Math.sign(event.deltaY));
    refreshPick(); redraw();
  }, { passive: false });
  window.addEventListener("keydown", (event) => {
    const key = event.key;
    if (key === " ") { state.paused = !state.paused; event.preventDefault(); }
    else if (key === "h" || key === "H") state.hud = { full: "compact", compact: "off", off: "full" }[state.hud];
    else if (key === "l" || key === "L") state.markers = !state.markers;
    else if (key === "e" || key === "E") state.pickMode = true;
    else if (key === "Escape") { state.picked = null; panel.style.display = "none"; }
    else if (key === "r" || key === "R") { reset(true); }
    else if (key === "Home") { reset(false); }
    else return;
    refreshPick(); redraw();
  });
  function reset(lightsToo) {
    const fresh = JSON.parse(JSON.stringify(initial));
    if (lightsToo) scene.lights = fresh.lights;
    scene.camera = fresh.camera;
    state.cameraMoved = false;
    cameraOrbit.start();
    for (const l of scene.lights) if (l.control && l.orbit) bindings[l.control.button] = { light: l };
  }

  // ---- what a driver (a test, a benchmark) reads ---------------------------------------------
  window.eggscene = {
    // The live angles in degrees and the camera, as `--set` would give them to the command
    // line (`lights.NAME.orbit.azimuth=...`, `camera.eye=[...]`).
    state() {
      const lights = {};
      for (const l of scene.lights) {
        if (l.orbit) lights[l.name] = { azimuth: deg(l.orbit.azimuth), elevation: deg(l.orbit.elevation),
                                        radius: l.orbit.radius };
      }
      return { time: state.time, paused: state.paused, lights, program: valuesProgram ? "values" : "scene",
               camera: { eye: scene.camera.eye, target: scene.camera.target }, errors: state.error.slice(),
               // the rasteriser's vertex grid (1 / 2^bits pixel): web/agreement.snap_sensitive
               subpixel_bits: gl.getParameter(gl.SUBPIXEL_BITS) };
    },
    pixels() {  // the frame as base64 RGB, top row first (what `eggscene render` writes)
      const [w, h] = size();
      const rgba = new Uint8Array(4 * w * h);
      gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, rgba);
      let text = "";
      const rowBytes = new Uint8Array(3 * w);
      for (let y = h - 1; y >= 0; y--) {
        for (let x = 0; x < w; x++) for (let c = 0; c < 3; c++) rowBytes[3 * x + c] = rgba[4 * (y * w + x) + c];
        text += String.fromCharCode.apply(null, rowBytes);
      }
      return btoa(text);
    },
    explain(x, y) { return pick(x, y); },
    frameLog() { return frameLog.slice(); },
    // The drag benchmark: `events` motion events of (dx, dy) on `button`, each followed by
    // a frame, timed to the frame's end (a one-pixel read waits for the GPU, as glFinish):
    // per event, ms, {move: the controller, draw: draw()'s JavaScript and GL calls, frame:
    // from the move to the frame's end}. `still`: the same frames with nothing moved.
    benchDrag(button, events, dx, dy, still = false) {
      held.clear(); held.add(button);
      const binding = bindings[button];
      if (binding && binding.light) orient(binding.light.orbit, viewMatrix());
      const out = { move: [], draw: [], frame: [] };
      const px = new Uint8Array(4);
      for (let i = 0; i < events; i++) {
        const start = performance.now();
        if (!still) moveBy(dx, i % 2 ? dy : -dy, false);
        const moved = performance.now();
        draw();
        const drawn = performance.now();
        gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
        const end = performance.now();
        out.move.push(moved - start); out.draw.push(drawn - moved); out.frame.push(end - moved);
      }
      held.clear();
      return out;
    },
    // The baseline: `frames` empty frames (the clear of draw(), the same one-pixel read).
    benchEmpty(frames) {
      const out = [], px = new Uint8Array(4), [w, h] = size();
      for (let i = 0; i < frames; i++) {
        const start = performance.now();
        gl.viewport(0, 0, w, h);
        gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
        gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
        out.push(performance.now() - start);
      }
      return out;
    },
  };

  try {
    if (!gl) throw new Error("this browser gives no WebGL2 context");
    lit = link();
    draws = meshes.map(upload);
    markerGl = markerSetup();
  } catch (error) {
    state.error.push(error.message);
    showErrors();
    document.body.dataset.failed = "1";
    throw error;
  }
  showErrors();
  draw();
  dirty = false;
  if (params.has("pick")) {
    const [px, py] = params.get("pick").split(",").map(Number);
    if (Number.isInteger(px) && Number.isInteger(py) && px >= 0 && py >= 0 && px < size()[0] && py < size()[1]) {
      pick(px, py);
      draw();
    } else state.error.push(`?pick=${params.get("pick")}: expected X,Y inside the ${size().join("x")} image`);
    showErrors();
  }
  requestAnimationFrame(frame);
})();
