// Fixed-function fragment shader: the texture environment GL_MODULATE (the texture
// multiplies the primary colour), then the secondary colour added on top
// (SEPARATE_SPECULAR only: under GL_SINGLE_COLOR the primary colour holds the specular
// term, so that the texture multiplies it too). Under two-sided lighting (TWO_SIDED) back
// faces take the back colours. SHADING_PHONG evaluates the same
// equation per fragment from the interpolated eye position and renormalized normal (no
// fixed-function pipeline does that; the legacy backend refuses it). ALPHA_TEST (a cut-out
// texture) discards the fragments whose textured alpha is below u_alphaCutoff, as
// glAlphaFunc(GL_GEQUAL, cutoff) with GL_ALPHA_TEST does.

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
SHADED in vec3 v_frontPrimary;
#if defined(SEPARATE_SPECULAR)
SHADED in vec3 v_frontSecondary;
#endif
#if defined(TWO_SIDED)
SHADED in vec3 v_backPrimary;
#if defined(SEPARATE_SPECULAR)
SHADED in vec3 v_backSecondary;
#endif
#endif
#endif

#if defined(USE_TEXTURE)
in vec2 v_texcoord;
uniform sampler2D u_diffuseTexture;
#endif
#if defined(ALPHA_TEST)
uniform float u_alphaCutoff;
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
    vec4 frontPrimary = vec4(v_frontPrimary, 1.0);
    vec3 frontSecondary = vec3(0.0);
    vec4 backPrimary = vec4(0.0);
    vec3 backSecondary = vec3(0.0);
#if defined(SEPARATE_SPECULAR)
    frontSecondary = v_frontSecondary;
#endif
#if defined(TWO_SIDED)
    backPrimary = vec4(v_backPrimary, 1.0);
#if defined(SEPARATE_SPECULAR)
    backSecondary = v_backSecondary;
#endif
#endif
#endif

#if defined(TWO_SIDED)
    bool back = !gl_FrontFacing;
#else
    bool back = false;
#endif
    vec4 primary = back ? backPrimary : frontPrimary;
    vec3 secondary = back ? backSecondary : frontSecondary;

#if defined(USE_TEXTURE)
    vec4 color = primary * texture(u_diffuseTexture, v_texcoord);
#else
    vec4 color = primary;
#endif
#if defined(ALPHA_TEST)
    if (color.a < u_alphaCutoff)
        discard;
#endif
#if defined(SEPARATE_SPECULAR)
    color.rgb += secondary;
#endif
    resultingColor = color;
}
