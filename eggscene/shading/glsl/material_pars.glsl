// The material of the object being drawn (docs/scene-format.md, materials) and the global ambient.
// With TWO_SIDED each uniform has a u_back_ twin: the node's back_material, for back faces.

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

#if defined(TWO_SIDED)
uniform vec3 u_back_ka;
#if NUM_POINT_LIGHTS > 0
uniform vec3 u_back_kd;
#endif
#if defined(USE_SPECULAR)
uniform vec3 u_back_ks;
uniform float u_back_shininess;
#endif
#if defined(USE_EMISSION)
uniform vec3 u_back_ke;
#endif
#endif

// One side's reflectances, as shade() takes them.
struct Material {
    vec3 ka;
#if NUM_POINT_LIGHTS > 0
    vec3 kd;
#endif
#if defined(USE_SPECULAR)
    vec3 ks;
    float shininess;
#endif
#if defined(USE_EMISSION)
    vec3 ke;
#endif
};

Material front_material()
{
    Material m;
    m.ka = u_ka;
#if NUM_POINT_LIGHTS > 0
    m.kd = u_kd;
#endif
#if defined(USE_SPECULAR)
    m.ks = u_ks;
    m.shininess = u_shininess;
#endif
#if defined(USE_EMISSION)
    m.ke = u_ke;
#endif
    return m;
}

#if defined(TWO_SIDED)
Material back_material()
{
    Material m;
    m.ka = u_back_ka;
#if NUM_POINT_LIGHTS > 0
    m.kd = u_back_kd;
#endif
#if defined(USE_SPECULAR)
    m.ks = u_back_ks;
    m.shininess = u_back_shininess;
#endif
#if defined(USE_EMISSION)
    m.ke = u_back_ke;
#endif
    return m;
}
#endif
