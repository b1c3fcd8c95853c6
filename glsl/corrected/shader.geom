// Flat shading in a geometry shader (FLAT_GEOMETRY): the face normal is the cross product
// of two edges in object space, taken to world space by u_normalMat (exactly the
// duplicated-vertex method's face normal), and the triangle is lit once, at its last
// (provoking) vertex, so every point of it has the same colour (with USE_VERTEX_COLOR,
// that vertex's colour, as the duplicated-vertex method lights with).

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

uniform mat3 u_normalMat;

in vec3 g_worldPosition[];
in vec3 g_objectPosition[];
#if defined(USE_TEXTURE)
in vec2 g_texcoord[];
out vec2 v_texcoord;
#endif
#if defined(USE_VERTEX_COLOR)
in vec3 g_color[];
#endif

flat out vec3 v_ambientDiffuse;
flat out vec3 v_specular;

void main(void)
{
    vec3 faceNormal = u_normalMat * cross(g_objectPosition[1] - g_objectPosition[0],
                                          g_objectPosition[2] - g_objectPosition[0]);
#if defined(USE_VERTEX_COLOR)
    vec3 color = g_color[2];
#else
    vec3 color = vec3(1.0);
#endif
    vec3 ambientDiffuse;
    vec3 specular;
    lightingAt(g_worldPosition[2], faceNormal, faceNormal, color, ambientDiffuse, specular);
    for (int i = 0; i < 3; ++i)
    {
        gl_Position = gl_in[i].gl_Position;
        v_ambientDiffuse = ambientDiffuse;
        v_specular = specular;
#if defined(USE_TEXTURE)
        v_texcoord = g_texcoord[i];
#endif
        EmitVertex();
    }
    EndPrimitive();
}
