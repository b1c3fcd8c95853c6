// Corrected fragment shader: SHADING_PHONG lights here from the interpolated world
// position and normal; Gouraud and flat shading receive the lit parts. The texture
// modulates ambient + diffuse; specular is added on top. The framebuffer clamps on write.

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

out vec4 resultingColor;

void main(void)
{
#if defined(SHADING_PHONG)
    vec3 ambientDiffuse;
    vec3 specular;
#if defined(USE_VERTEX_COLOR)
    vec3 color = v_color;
#else
    vec3 color = vec3(1.0);
#endif
    lightingAt(v_worldPosition, v_normal, color, ambientDiffuse, specular);
#else
    vec3 ambientDiffuse = v_ambientDiffuse;
    vec3 specular = v_specular;
#endif

#if defined(USE_TEXTURE)
    vec3 diffuseColor = texture(u_diffuseTexture, v_texcoord).rgb;
#else
    vec3 diffuseColor = vec3(1.0);
#endif

    resultingColor = vec4(diffuseColor * ambientDiffuse + specular, 1.0);
}
