// The tutorial's vertex shader. Correction T0: the stray, duplicated
// `out vec2 o_texcoords,` line is removed. The other corrections are in lighting.glsl.
// Shading variants: SHADING_PHONG passes N, L, V on (the tutorial's shader as printed);
// SHADING_GOURAUD lights here; SHADING_FLAT lights here with the duplicated vertices' face
// normal (the provoking, i.e. last, vertex's colour is used), or with FLAT_GEOMETRY passes
// positions on to the geometry shader.

// attributes
layout(location = 0) in vec3 i_position; // xyz - position
layout(location = 1) in vec3 i_normal; // xyz - normal
layout(location = 2) in vec2 i_texcoord0; // xy - texture coords
#if defined(USE_VERTEX_COLOR)
layout(location = 3) in vec3 i_color; // rgb - vertex colour
#endif

// matrices
uniform mat4 u_modelMat;
uniform mat4 u_viewMat;
uniform mat4 u_projMat;
uniform mat3 u_normalMat;

// data for the next stage
#if defined(SHADING_PHONG)
out vec3 o_normal;
out vec3 o_toLight;
out vec3 o_toCamera;
out vec2 o_texcoords;
#elif defined(SHADING_GOURAUD)
out vec3 o_lighting;
out vec2 o_texcoords;
#elif defined(FLAT_GEOMETRY)
out vec3 g_worldPosition;
out vec3 g_objectPosition;
out vec2 g_texcoords;
#else
flat out vec3 o_lighting;
out vec2 o_texcoords;
#endif
#if defined(USE_VERTEX_COLOR) && defined(SHADING_PHONG)
out vec3 o_color;
#elif defined(USE_VERTEX_COLOR) && defined(FLAT_GEOMETRY)
out vec3 g_color;
#endif

void main(void)
{
    // position in world space
    vec4 worldPosition = u_modelMat * vec4(i_position, 1);

    // vertex colour (USE_VERTEX_COLOR)
#if defined(USE_VERTEX_COLOR)
    vec3 color = i_color;
#else
    vec3 color = vec3(1);
#endif

#if defined(SHADING_PHONG)
    // normal in world space
    o_normal = normalize(u_normalMat * i_normal);

    // direction to light
    o_toLight = directionToLight(worldPosition.xyz);

    // direction to camera
    o_toCamera = normalize(u_cameraPosition - worldPosition.xyz);

    // texture coordinates to fragment shader
    o_texcoords = i_texcoord0;
#if defined(USE_VERTEX_COLOR)
    o_color = color;
#endif
#elif defined(FLAT_GEOMETRY)
    g_worldPosition = worldPosition.xyz;
    g_objectPosition = i_position;
    g_texcoords = i_texcoord0;
#if defined(USE_VERTEX_COLOR)
    g_color = color;
#endif
#else
    o_lighting = lightingAt(worldPosition.xyz, u_normalMat * i_normal, color);
    o_texcoords = i_texcoord0;
#endif

    // screen space coordinates of the vertex
    gl_Position = u_projMat * u_viewMat * worldPosition;
}
