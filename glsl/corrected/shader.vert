// Corrected vertex shader. SHADING_PHONG passes the world position and normal on;
// SHADING_GOURAUD lights here; SHADING_FLAT lights here with the duplicated vertices' face
// normal (the provoking, i.e. last, vertex's colour is used), or with FLAT_GEOMETRY passes
// positions on to the geometry shader. USE_TEXTURE adds the texcoord attribute,
// USE_VERTEX_COLOR the colour attribute (lit with here, or passed on).

layout(location = 0) in vec3 i_position;
layout(location = 1) in vec3 i_normal;
#if defined(USE_TEXTURE)
layout(location = 2) in vec2 i_texcoord0;
#endif
#if defined(USE_VERTEX_COLOR)
layout(location = 3) in vec3 i_color;
#endif

uniform mat4 u_modelMat;
uniform mat4 u_viewMat;
uniform mat4 u_projMat;
uniform mat3 u_normalMat;

#if defined(SHADING_PHONG)
out vec3 v_worldPosition;
out vec3 v_normal;
#elif defined(SHADING_GOURAUD)
out vec3 v_ambientDiffuse;
out vec3 v_specular;
#elif defined(FLAT_GEOMETRY)
out vec3 g_worldPosition;
out vec3 g_objectPosition;
#else
flat out vec3 v_ambientDiffuse;
flat out vec3 v_specular;
#endif

#if defined(USE_TEXTURE) && defined(FLAT_GEOMETRY)
out vec2 g_texcoord;
#elif defined(USE_TEXTURE)
out vec2 v_texcoord;
#endif

#if defined(USE_VERTEX_COLOR) && defined(FLAT_GEOMETRY)
out vec3 g_color;
#elif defined(USE_VERTEX_COLOR) && defined(SHADING_PHONG)
out vec3 v_color;
#endif

void main(void)
{
    vec4 worldPosition = u_modelMat * vec4(i_position, 1.0);
    vec3 normal = safeNormalize(u_normalMat * i_normal);
#if defined(USE_VERTEX_COLOR)
    vec3 color = i_color;
#else
    vec3 color = vec3(1.0);
#endif

#if defined(SHADING_PHONG)
    v_worldPosition = worldPosition.xyz;
    v_normal = normal;
#elif defined(FLAT_GEOMETRY)
    g_worldPosition = worldPosition.xyz;
    g_objectPosition = i_position;
#else
    lightingAt(worldPosition.xyz, normal, vec3(0.0), color, v_ambientDiffuse, v_specular);
#endif

#if defined(USE_VERTEX_COLOR) && defined(FLAT_GEOMETRY)
    g_color = color;
#elif defined(USE_VERTEX_COLOR) && defined(SHADING_PHONG)
    v_color = color;
#endif

#if defined(USE_TEXTURE) && defined(FLAT_GEOMETRY)
    g_texcoord = i_texcoord0;
#elif defined(USE_TEXTURE)
    v_texcoord = i_texcoord0;
#endif

    gl_Position = u_projMat * u_viewMat * worldPosition;
}
