# yaml-language-server: $schema=../docs/eggscene.schema.json
# Fig. 3 of the exercise: the same light and material on the parametric egg drawn as triangles
# without normals. Every vertex gets OpenGL's default normal (0, 0, 1), so the egg looks flat:
# lighting needs a normal at every vertex.
title: "Fig. 3: the egg without normals"
window: {size: [800, 800], background: [0, 0, 0]}

camera:
  eye: [0, 0, 20]
  target: [0, 0, 0]
  fov_y: 70

lighting:
  shading: gouraud

materials:
  white: {ambient: [1, 1, 1], diffuse: [1, 1, 1], specular: [1, 1, 1], shininess: 20}

objects:
  - name: egg
    shape: egg
    resolution: 128
    normals: none
    material: white
    position: [0, -5, 0]

lights:
  - name: white
    color: [1, 1, 1]
    ambient: [0.1, 0.1, 0.1]
    attenuation: {constant: 1, linear: 0.05, quadratic: 0.001}
    position: [0, 0, 10]
