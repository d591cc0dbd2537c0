# yaml-language-server: $schema=../docs/eggscene.schema.json
# A torus of your own: three formulas in u and v. Its r_u x r_v points inward as written;
# derived normals are flipped outward because the enclosed volume comes out negative.
title: "A parametric torus, derived normals"
window: {size: [800, 800], background: [0.05, 0.05, 0.08]}

camera:
  eye: [0, 6, 9]
  target: [0, 0, 0]
  fov_y: 50

objects:
  - name: torus
    shape: parametric
    x: "(3 + cos(2*pi*v)) * cos(2*pi*u)"
    y: "sin(2*pi*v)"
    z: "(3 + cos(2*pi*v)) * sin(2*pi*u)"
    u: [0, 1]
    v: [0, 1]
    resolution: [128, 64]
    normals: derived
    material: {ambient: [0.2, 0.1, 0.05], diffuse: [0.9, 0.5, 0.2], specular: [1, 1, 1], shininess: 40}

lights:
  - name: key
    color: [1, 1, 1]
    ambient: [0.1, 0.1, 0.1]
    position: [5, 8, 6]
  - name: fill
    color: [0.3, 0.4, 0.8]
    position: [-6, 2, -4]
