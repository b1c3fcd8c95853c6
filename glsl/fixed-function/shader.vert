// Fixed-function vertex shader: transforms as the fixed-function pipeline does (eye
// position by the modelview, clip position by the CPU-computed modelview-projection
// product, normal by n M^-1) and lights the vertex (SHADING_GOURAUD, SHADING_FLAT: the
// `flat` varyings take the provoking, i.e. last, vertex's colours, which is what
// glShadeModel(GL_FLAT) does); SHADING_PHONG passes eye position and normal (and the
// USE_VERTEX_COLOR colour) on instead. Only the colours the fragment shader can use are
// passed on: the secondary ones under SEPARATE_SPECULAR, the back ones under TWO_SIDED;
// the primary colours' alpha is always 1, so they travel as RGB.

#if defined(SHADING_FLAT)
#define SHADED flat
#else
#define SHADED smooth
#endif

layout(location = 0) in vec3 i_position;
layout(location = 1) in vec3 i_normal;
#if defined(USE_TEXTURE)
layout(location = 2) in vec2 i_texcoord0;
out vec2 v_texcoord;
#endif
#if defined(USE_VERTEX_COLOR)
layout(location = 3) in vec3 i_color;
#endif

uniform mat4 u_modelViewMat;
uniform mat4 u_mvpMat;

#if defined(SHADING_PHONG)
out vec3 v_eyePosition;
out vec3 v_normal;
#if defined(USE_VERTEX_COLOR)
out vec3 v_color;
#endif
#else
SHADED out vec3 v_frontPrimary;
#if defined(SEPARATE_SPECULAR)
SHADED out vec3 v_frontSecondary;
#endif
#if defined(TWO_SIDED)
SHADED out vec3 v_backPrimary;
#if defined(SEPARATE_SPECULAR)
SHADED out vec3 v_backSecondary;
#endif
#endif
#endif

void main(void)
{
    vec4 eyePosition = u_modelViewMat * vec4(i_position, 1.0);
    vec3 normal = eyeNormal(i_normal);
#if defined(USE_VERTEX_COLOR)
    vec3 vertexColor = i_color;
#else
    vec3 vertexColor = vec3(1.0);
#endif

#if defined(SHADING_PHONG)
    v_eyePosition = eyePosition.xyz;
    v_normal = normal;
#if defined(USE_VERTEX_COLOR)
    v_color = vertexColor;
#endif
#else
    vec4 frontPrimary, backPrimary;
    vec3 frontSecondary, backSecondary;
    lightVertex(eyePosition.xyz, normal, vertexColor, frontPrimary, frontSecondary,
                backPrimary, backSecondary);
    v_frontPrimary = frontPrimary.rgb;
#if defined(SEPARATE_SPECULAR)
    v_frontSecondary = frontSecondary;
#endif
#if defined(TWO_SIDED)
    v_backPrimary = backPrimary.rgb;
#if defined(SEPARATE_SPECULAR)
    v_backSecondary = backSecondary;
#endif
#endif
#endif

#if defined(USE_TEXTURE)
    v_texcoord = i_texcoord0;
#endif

    gl_Position = u_mvpMat * vec4(i_position, 1.0);
}
