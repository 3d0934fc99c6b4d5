in vec4 v_color;
in vec2 v_uv;
uniform sampler2D u_font;  // glyph coverage (render/font.h)
void main() {
  float cover = v_uv.x < 0.0 ? 1.0 : texture(u_font, v_uv).r;
  emit(vec4(v_color.rgb, v_color.a * cover), 0u);
}
