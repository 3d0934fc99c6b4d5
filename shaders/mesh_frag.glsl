in vec3 v_normal;
in vec3 v_view_pos;
flat in vec4 v_color;
flat in uint v_id;
// Decals lie on one side of a face: drop them where the face turns away from the eye.
uniform int u_cull_back;
uniform mat4 u_proj;
void main() {
  // Toward the eye: from the point (perspective) or along +z (orthographic, P33 = 1).
  vec3 to_eye = u_proj[3][3] > 0.5 ? vec3(0.0, 0.0, 1.0) : -v_view_pos;
  if (u_cull_back != 0 && dot(v_normal, to_eye) <= 0.0) discard;
  emit(v_color, v_id);
}
