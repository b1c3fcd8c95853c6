// The tutorial's fragment shader. Corrections:
//  T5  `layout(location = 0) uniform sampler2D` needs GLSL 4.30 or
//      ARB_explicit_uniform_location; the sampler is a plain uniform bound to unit 0.
//  T6  `float Iamb = ambientLighting();` (and Idif, Ispe) assigned a vec3 to a float;
//      they are vec3.
// SHADING_PHONG lights here (the tutorial's main as printed); Gouraud and flat shading
// receive the lit colour and multiply the texture into it as the tutorial's main does.

// data from the previous stage
#if defined(SHADING_PHONG)
in vec3 o_normal;
in vec3 o_toLight;
in vec3 o_toCamera;
#if defined(USE_VERTEX_COLOR)
in vec3 o_color;
#endif
#elif defined(SHADING_GOURAUD)
in vec3 o_lighting;
#else
flat in vec3 o_lighting;
#endif
in vec2 o_texcoords;

// texture with diffuse color of the object
uniform sampler2D u_diffuseTexture;

// color for framebuffer
out vec4 resultingColor;

void main(void)
{
#if defined(SHADING_PHONG)
    // normalize vectors after interpolation
    vec3 L = normalize(o_toLight);
    vec3 V = normalize(o_toCamera);
    vec3 N = normalize(o_normal);

    // vertex colour (USE_VERTEX_COLOR)
#if defined(USE_VERTEX_COLOR)
    vec3 color = o_color;
#else
    vec3 color = vec3(1);
#endif

    // get Blinn-Phong reflectance components
    vec3 Iamb = ambientLighting(color);
    vec3 Idif = diffuseLighting(N, L, color);
    vec3 Ispe = specularLighting(N, L, V);
    vec3 lighting = Iamb + Idif + Ispe;
#else
    vec3 lighting = o_lighting;
#endif

    // diffuse color of the object from texture
    vec3 diffuseColor = texture(u_diffuseTexture, o_texcoords).rgb;

    // combination of all components and diffuse color of the object
    resultingColor.xyz = diffuseColor * lighting;
    resultingColor.a = 1;
}
