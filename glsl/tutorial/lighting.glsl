// The tutorial's lighting functions (Blinn-Phong / Phong reflection), shared by every stage
// that lights. The loader puts this file after `#version` and the variant's #defines.
//
// Corrections to the tutorial's printed code (also listed in README.md):
//  T1  `specularLighting` had no `return` in its first form and a garbled second form
//      (`pow(dot(N, L), u_specular shininess)`); it returns K_spec * M_spec * I_spec.
//  T2  `pow(dot(N, H), shininess)` clamps its base to [0, 1], as the text's equation
//      I_spec = clamp(N . H, 0, 1)^shininess says (GLSL leaves pow undefined for a negative
//      base; llvmpipe returns NaN).
//  T3  The Phong reflection model uses R = reflect(-L, N): GLSL's reflect() takes the
//      incident direction, the text's `reflect(L, N)` would reflect the wrong way.
//  T4  A directional light (LIGHT_DIRECTIONAL) passes the direction *to* the light in
//      u_lightPosition; the tutorial has point lights only.
//  T7  USE_VERTEX_COLOR (not in the tutorial): the mesh's vertex colour replaces the
//      material's ambient and diffuse reflectance (GL_COLOR_MATERIAL with
//      GL_AMBIENT_AND_DIFFUSE); the callers pass it as `color` (white without the define,
//      where it is not read).
// NO_DIFFUSE and NO_SPECULAR switch those terms off, to follow the tutorial's sections one
// at a time (`render.terms`; the steps of assets/scenes/tutorial/); without them all three are lit.
// NO_SPECULAR_GUARD drops the tutorial's rule "specular only where N . L > 0"
// (`render.specular_guard = false`), to show the highlight it keeps off the dark side.
// Kept as the tutorial does it: world-space lighting, L and V normalized per vertex and
// interpolated, the texture multiplying all three terms, pow(0, 0) left to the driver.

// position of light and camera (world space relative to the eye by default: src/scene/frame.rs)
uniform vec3 u_lightPosition;
uniform vec3 u_cameraPosition;

// parameters of the light
uniform vec3 u_lightAmbientIntensity;
uniform vec3 u_lightDiffuseIntensity;
uniform vec3 u_lightSpecularIntensity;

// parameters of the material
uniform vec3 u_matAmbientReflectance;
uniform vec3 u_matDiffuseReflectance;
uniform vec3 u_matSpecularReflectance;
uniform float u_matShininess;

// the ambient reflectance: the material's, or the vertex colour (USE_VERTEX_COLOR)
vec3 ambientReflectance(in vec3 color)
{
#if defined(USE_VERTEX_COLOR)
    return color;
#else
    return u_matAmbientReflectance;
#endif
}

// the diffuse reflectance: the material's, or the vertex colour (USE_VERTEX_COLOR)
vec3 diffuseReflectance(in vec3 color)
{
#if defined(USE_VERTEX_COLOR)
    return color;
#else
    return u_matDiffuseReflectance;
#endif
}

// returns intensity of reflected ambient lighting
vec3 ambientLighting(in vec3 color)
{
    return ambientReflectance(color) * u_lightAmbientIntensity;
}

// returns intensity of diffuse reflection
vec3 diffuseLighting(in vec3 N, in vec3 L, in vec3 color)
{
#if defined(NO_DIFFUSE)
    return vec3(0);
#else
    // calculation as for Lambertian reflection
    float diffuseTerm = clamp(dot(N, L), 0, 1);
    return diffuseReflectance(color) * u_lightDiffuseIntensity * diffuseTerm;
#endif
}

// returns intensity of specular reflection
vec3 specularLighting(in vec3 N, in vec3 L, in vec3 V)
{
#if defined(NO_SPECULAR)
    return vec3(0);
#else
    float specularTerm = 0;

    // calculate specular reflection only if
    // the surface is oriented to the light source
#if defined(NO_SPECULAR_GUARD)
    if (true)
#else
    if (dot(N, L) > 0)
#endif
    {
#if defined(REFLECTION_BLINN_PHONG)
        // half vector
        vec3 H = normalize(L + V);
        specularTerm = pow(clamp(dot(N, H), 0, 1), u_matShininess);
#else
        // reflected direction to light
        vec3 R = reflect(-L, N);
        specularTerm = pow(clamp(dot(V, R), 0, 1), u_matShininess);
#endif
    }
    return u_matSpecularReflectance * u_lightSpecularIntensity * specularTerm;
#endif
}

// direction from a world-space point to the light, normalized
vec3 directionToLight(in vec3 worldPosition)
{
#if defined(LIGHT_DIRECTIONAL)
    return normalize(u_lightPosition);
#else
    return normalize(u_lightPosition - worldPosition);
#endif
}

// the sum Iamb + Idif + Ispe of the tutorial's main(), evaluated at one point; used where
// the lighting is computed per vertex (Gouraud) or per triangle (flat)
vec3 lightingAt(in vec3 worldPosition, in vec3 normal, in vec3 color)
{
    vec3 L = directionToLight(worldPosition);
    vec3 V = normalize(u_cameraPosition - worldPosition);
    vec3 N = normalize(normal);
    return ambientLighting(color) + diffuseLighting(N, L, color) + specularLighting(N, L, V);
}
