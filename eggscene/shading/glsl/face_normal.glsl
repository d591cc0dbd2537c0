// The geometric normal of a triangle, for flat shading (lit_geometry).
//
// cross(b - a, c - a) is the normal of the counter-clockwise winding a, b, c, as
// Mesh.face_normals() computes it: outward for the egg's and the teapot's triangles. Each
// edge is scaled by its largest component first so that the cross product of tiny edges (a
// small, distant triangle) does not underflow to zero; a degenerate triangle gets the zero
// normal, which lights nothing (safe_math).

vec3 scaled(vec3 v)
{
    float m = max(max(abs(v.x), abs(v.y)), abs(v.z));
    return m > 0.0 ? v / m : v;
}

vec3 face_normal(vec3 a, vec3 b, vec3 c)  // a, b, c: the corners in winding order, eye space
{
    return safe_normalize(cross(scaled(b - a), scaled(c - a)));  // eye space, unit or zero
}
