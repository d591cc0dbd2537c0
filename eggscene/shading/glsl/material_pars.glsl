// The material of the object being drawn (docs/scene-format.md, materials) and the global ambient.
// The material's uniforms, their u_back_ twins for back faces (TWO_SIDED) and struct Material
// with front_material() and back_material() are generated from the table in
// eggscene/shading/materials.py, under the formula's names (ka, kd, ks, shininess, ke).

uniform vec3 u_global_ambient;  // Ga, added as ka * Ga
#include <material_uniforms>
