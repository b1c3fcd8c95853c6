// Flat shading in a geometry shader (FLAT_GEOMETRY), as the tutorial's text describes:
// the face normal is computed on the fly as the cross product of two edges (in object
// space, then taken to world space by u_normalMat, exactly like the duplicated-vertex
// method's CPU face normal), and the triangle is lit once, at its last vertex (the
// provoking vertex), so every point of it has the same colour (with USE_VERTEX_COLOR,
// that vertex's colour, as the duplicated-vertex method lights with).

layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

uniform mat3 u_normalMat;

in vec3 g_worldPosition[];
in vec3 g_objectPosition[];
in vec2 g_texcoords[];
#if defined(USE_VERTEX_COLOR)
in vec3 g_color[];
#endif

flat out vec3 o_lighting;
out vec2 o_texcoords;

void main(void)
{
    vec3 faceNormal = u_normalMat * cross(g_objectPosition[1] - g_objectPosition[0],
                                          g_objectPosition[2] - g_objectPosition[0]);
#if defined(USE_VERTEX_COLOR)
    vec3 color = g_color[2];
#else
    vec3 color = vec3(1);
#endif
    vec3 lighting = lightingAt(g_worldPosition[2], faceNormal, color);
    for (int i = 0; i < 3; ++i)
    {
        gl_Position = gl_in[i].gl_Position;
        o_lighting = lighting;
        o_texcoords = g_texcoords[i];
        EmitVertex();
    }
    EndPrimitive();
}
