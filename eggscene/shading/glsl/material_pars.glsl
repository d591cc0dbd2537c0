// The material of the object being drawn (SCENE_FORMAT.md, materials) and the global ambient.

uniform vec3 u_ka;              // ambient reflectance
uniform vec3 u_global_ambient;  // Ga, added as ka * Ga
#if NUM_POINT_LIGHTS > 0
uniform vec3 u_kd;              // diffuse reflectance
#endif
#if defined(USE_SPECULAR)
uniform vec3 u_ks;              // specular reflectance
uniform float u_shininess;      // n >= 0, already limited by the preset (128 for fixed-function)
#endif
#if defined(USE_EMISSION)
uniform vec3 u_ke;              // emission
#endif
