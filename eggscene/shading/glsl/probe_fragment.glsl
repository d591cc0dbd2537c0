#version 330 core
// The grader's probe: each point's light_term value as it is, NaN and infinity included.

flat in vec3 v_value;
layout(location = 0) out vec4 frag_color;

void main()
{
    frag_color = vec4(v_value, 1.0);
}
