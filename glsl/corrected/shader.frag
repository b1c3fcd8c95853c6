// Corrected fragment shader: SHADING_PHONG lights here from the interpolated world
// position and normal; Gouraud and flat shading receive the lit parts. The texture
// modulates ambient + diffuse; specular and the material's emission (C10) are added on
// top. The framebuffer clamps on write.
// ALPHA_TEST (a cut-out texture: foliage, fences) discards the fragments whose texture
// alpha is below u_alphaCutoff, as glAlphaFunc(GL_GEQUAL, cutoff) keeps the others.

#if defined(SHADING_PHONG)
in vec3 v_worldPosition;
in vec3 v_normal;
#if defined(USE_VERTEX_COLOR)
in vec3 v_color;
#endif
#elif defined(SHADING_GOURAUD)
in vec3 v_ambientDiffuse;
in vec3 v_specular;
#else
flat in vec3 v_ambientDiffuse;
flat in vec3 v_specular;
#endif

#if defined(USE_TEXTURE)
in vec2 v_texcoord;
uniform sampler2D u_diffuseTexture;
#endif
#if defined(ALPHA_TEST)
uniform float u_alphaCutoff;
#endif
// C10: the light the surface gives off itself (GL_EMISSION; a glTF emissiveFactor)
uniform vec3 u_matEmission;

out vec4 resultingColor;

void main(void)
{
#if defined(SHADING_PHONG)
#if defined(TWO_SIDED)
    // C8: the triangle's plane, from the world position's screen derivatives (before any
    // discard, where derivatives are defined)
    vec3 faceNormal = cross(dFdx(v_worldPosition), dFdy(v_worldPosition));
#else
    vec3 faceNormal = vec3(0.0);
#endif
#endif
#if defined(USE_TEXTURE)
    vec4 texel = texture(u_diffuseTexture, v_texcoord);
#else
    vec4 texel = vec4(1.0);
#endif
#if defined(ALPHA_TEST)
    if (texel.a < u_alphaCutoff)
        discard;
#endif

#if defined(SHADING_PHONG)
    vec3 ambientDiffuse;
    vec3 specular;
#if defined(USE_VERTEX_COLOR)
    vec3 color = v_color;
#else
    vec3 color = vec3(1.0);
#endif
    lightingAt(v_worldPosition, v_normal, faceNormal, color, ambientDiffuse, specular);
#else
    vec3 ambientDiffuse = v_ambientDiffuse;
    vec3 specular = v_specular;
#endif

    vec3 diffuseColor = texel.rgb;
    resultingColor = vec4(diffuseColor * ambientDiffuse + specular + u_matEmission, 1.0);
}
