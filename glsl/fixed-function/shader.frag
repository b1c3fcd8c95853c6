// Fixed-function fragment shader: the texture environment GL_MODULATE (the texture
// multiplies the primary colour), then the secondary colour added on top (zero under
// GL_SINGLE_COLOR, so that there the texture multiplies the specular term too). Under
// two-sided lighting back faces take the back colours. SHADING_PHONG evaluates the same
// equation per fragment from the interpolated eye position and renormalized normal (no
// fixed-function pipeline does that; the legacy backend refuses it).

#if defined(SHADING_FLAT)
#define SHADED flat
#else
#define SHADED smooth
#endif

#if defined(SHADING_PHONG)
in vec3 v_eyePosition;
in vec3 v_normal;
#if defined(USE_VERTEX_COLOR)
in vec3 v_color;
#endif
#else
SHADED in vec4 v_frontPrimary;
SHADED in vec3 v_frontSecondary;
SHADED in vec4 v_backPrimary;
SHADED in vec3 v_backSecondary;
#endif

#if defined(USE_TEXTURE)
in vec2 v_texcoord;
uniform sampler2D u_diffuseTexture;
#endif

out vec4 resultingColor;

void main(void)
{
#if defined(SHADING_PHONG)
    vec4 frontPrimary;
    vec3 frontSecondary;
    vec4 backPrimary;
    vec3 backSecondary;
#if defined(USE_VERTEX_COLOR)
    vec3 vertexColor = v_color;
#else
    vec3 vertexColor = vec3(1.0);
#endif
    lightVertex(v_eyePosition, normalizeRsq(v_normal), vertexColor, frontPrimary, frontSecondary,
                backPrimary, backSecondary);
#else
    vec4 frontPrimary = v_frontPrimary;
    vec3 frontSecondary = v_frontSecondary;
    vec4 backPrimary = v_backPrimary;
    vec3 backSecondary = v_backSecondary;
#endif

    bool back = u_twoSided && !gl_FrontFacing;
    vec4 primary = back ? backPrimary : frontPrimary;
    vec3 secondary = back ? backSecondary : frontSecondary;

#if defined(USE_TEXTURE)
    vec4 color = primary * texture(u_diffuseTexture, v_texcoord);
#else
    vec4 color = primary;
#endif
    color.rgb += secondary;
    resultingColor = color;
}
