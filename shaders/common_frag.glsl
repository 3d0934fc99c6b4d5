// Prepended to every fragment shader (after #version and the MODE_* define). One output path
// for the three passes: colour (with its ids), the render-ID pass (uint ids), and weighted blended OIT
// (McGuire & Bavoil 2013, eq. 10 weight), whose two targets share one blend function:
// target 0 rgb = Σ c·a·w, alpha = Π(1 − a); target 1 r = Σ a·w.
#if defined(MODE_ID)
layout(location = 0) out uint out_id;
#elif defined(MODE_OIT)
layout(location = 0) out vec4 out_accum;
layout(location = 1) out vec4 out_weight;
#else
layout(location = 0) out vec4 out_color;
// The id of what is drawn, into a second target when the frame takes its ID image from the
// colour pass (FrameOptions::ids_from_color); discarded when no buffer is bound there.
layout(location = 1) out uint out_color_id;
#endif

void emit(vec4 color, uint id) {
#if defined(MODE_ID)
  out_id = id;
#elif defined(MODE_OIT)
  float a = color.a;
  float z = gl_FragCoord.z;
  float w = clamp(pow(min(1.0, a * 10.0) + 0.01, 3.0) * 1e8 * pow(1.0 - z * 0.9, 3.0), 1e-2, 3e3);
  out_accum = vec4(color.rgb * a * w, a);
  out_weight = vec4(a * w, 0.0, 0.0, 0.0);
#else
  out_color = color;
  out_color_id = id;
#endif
}
