// Flat shading's normal: the geometric normal of the triangle under the fragment.
//
// v_position is interpolated over one triangle, so its screen-space derivatives lie in the
// triangle's plane and their cross product is the plane's normal. That cross product faces
// the viewer; on a back face (the triangle is seen from behind) it is negated, so the result
// is always the normal of the triangle's counter-clockwise winding, Mesh.face_normals(),
// in eye space, whichever side is seen (the renderer sets glFrontFace to clockwise for a
// mirroring model-view, so this holds under a negative scale too). Each derivative is scaled by its largest component
// first so that the cross product of tiny derivatives (a small, distant triangle) does not
// underflow to zero.

vec3 scaled(vec3 v)
{
    float m = max(max(abs(v.x), abs(v.y)), abs(v.z));
    return m > 0.0 ? v / m : v;
}

vec3 flat_normal(vec3 p)  // p: eye space
{
    vec3 n = safe_normalize(cross(scaled(dFdx(p)), scaled(dFdy(p))));  // eye space
    return gl_FrontFacing ? n : -n;
}
