// Points as sphere impostors: one screen-aligned quad per point, radius in pixels, placed at
// the sphere's front (so depth comes from the quad: no gl_FragDepth, early depth tests stay on);
// the fragment shader carves the disc and shades it as a sphere (flat below 3 pixels).
// Vertex pulling: point gl_VertexID / 6; its data are two texels of u_data ((centre, radius),
// colour) and one of u_ids.
uniform samplerBuffer u_data;
uniform usamplerBuffer u_ids;
uniform mat4 u_view;
uniform mat4 u_proj;
uniform vec2 u_viewport;
uniform float u_width_scale;
out vec2 v_uv;
out vec4 v_color;
flat out uint v_id;
uniform float u_depth_bias;
flat out float v_small;
const vec2 kCorner[6] = vec2[6](vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, -1), vec2(1, 1),
                                vec2(-1, 1));
void main() {
  int inst = gl_VertexID / 6;
  vec4 t0 = texelFetch(u_data, inst * 2);
  vec4 vc = u_view * vec4(t0.xyz, 1.0);
  float r_px = t0.w * u_width_scale;
  // View-space length of r_px pixels at this depth (perspective: 2·depth / (P11 · height);
  // orthographic, P33 = 1: 2 / (P11 · height) at every depth).
  float depth = u_proj[3][3] > 0.5 ? 1.0 : max(-vc.z, 1e-6);
  float radius = r_px * 2.0 * depth / (u_proj[1][1] * u_viewport.y);
  vec4 cc = u_proj * vec4(vc.xy, vc.z + radius, 1.0);
  vec4 centre = u_proj * vc;
  vec2 k = kCorner[gl_VertexID - inst * 6];
  gl_Position = vec4(centre.xy / centre.w * cc.w, cc.z - u_depth_bias * cc.w, cc.w);
  gl_Position.xy += k * r_px / (0.5 * u_viewport) * cc.w;
  v_uv = k;
  v_color = texelFetch(u_data, inst * 2 + 1);
  v_id = texelFetch(u_ids, inst).r;
  v_small = r_px < 3.0 ? 1.0 : 0.0;
}
