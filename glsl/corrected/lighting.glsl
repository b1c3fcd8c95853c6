// Corrected Blinn-Phong / Phong lighting, shared by every stage that lights. The loader
// puts this file after `#version` and the variant's #defines (LIGHT_COUNT, REFLECTION_*).
// src/reference/ mirrors these functions name by name, in this order.
//
// What differs from the tutorial's set (README.md lists it):
//  C1  L and V are computed from the interpolated world position per fragment (Phong
//      shading), so point lights are exact on large triangles.
//  C2  Normalization is guarded: a zero (or non-finite-length) vector stays zero instead
//      of becoming NaN, so a zero normal lights with ambient only.
//  C3  Dot products are clamped to [0, 1] before pow(); shininess 0 gives 0^0 = 1, as the
//      fixed-function pipeline does, on every driver.
//  C4  The texture modulates the ambient and diffuse reflectances; specular is added on
//      top: C = K_amb M_amb I_amb + K_dif M_dif I_dif + K_spec M_spec I_spec per light.
//  C5  Several lights (LIGHT_COUNT of them), point (w = 1) or directional (w = 0, xyz the
//      direction to the light) in u_lightPosition[i].
//  C6  USE_VERTEX_COLOR: the mesh's vertex colour replaces the material's ambient and
//      diffuse reflectance (GL_COLOR_MATERIAL with GL_AMBIENT_AND_DIFFUSE); the callers
//      pass it as `color` (white without the define, where it is not read).
//  C7  UNLIT: a point cloud without normals is not lit; its colour is the diffuse
//      reflectance (the vertex colour, or the material's), which the texture modulates.
//  C8  TWO_SIDED: an open surface (a mesh that is not closed; every cut-out, whose
//      variant has it with ALPHA_TEST) is lit on the side the camera sees: the normal is
//      turned to the side of its triangle the eye is on (the fragment stage knows the
//      triangle's plane, faceNormal; the vertex stage only the normal, which it turns
//      toward the viewer where it points away). So near the silhouette of an open smooth
//      surface, where the interpolated normal turns slightly away from the eye on a
//      triangle that faces it, the normal is kept. A closed mesh shows only its outside and
//      keeps its normal as given.
//  C9  LIGHT_FALLOFF: the fixed-function pipeline's falloff of a light, on all three of
//      its terms: the spot cone (max(-L . s, 0)^exponent inside the cutoff, 0 outside, for
//      a cutoff other than 180 degrees) times the distance attenuation 1 / (k_c + k_l d +
//      k_q d^2) of a positional light, as glLight's GL_SPOT_* and GL_*_ATTENUATION give it
//      (the fixed-function set's F4-F6). A light without either has the factor 1.
//  C10 The material's emission is added to every fragment after texturing, as glTF adds
//      its emissive term (shader.frag); zero by default. The fixed-function pipeline adds
//      it before texturing (its primary colour), so a textured emissive object differs.
//
// Specialisations that change no result (src/skip.rs): NO_SPECULAR where the specular
// reflectance or every light's specular intensity is zero (the term is zero anyway);
// LIGHTS_DIRECTIONAL where every light is directional.

// u_lightPosition[i]: position (w = 1) or direction to the light (w = 0); positions, like
// u_cameraPosition and u_modelMat, are world space relative to the eye by default (frame.rs)
uniform vec4 u_lightPosition[LIGHT_COUNT];
uniform vec3 u_cameraPosition;

// parameters of the lights
uniform vec3 u_lightAmbientIntensity[LIGHT_COUNT];
uniform vec3 u_lightDiffuseIntensity[LIGHT_COUNT];
uniform vec3 u_lightSpecularIntensity[LIGHT_COUNT];

// parameters of the material
uniform vec3 u_matAmbientReflectance;
uniform vec3 u_matDiffuseReflectance;
uniform vec3 u_matSpecularReflectance;
uniform float u_matShininess;

#if defined(LIGHT_FALLOFF)
// C9: k_c, k_l, k_q; the unit spot direction (world space), exponent, cutoff in degrees
// (180: no cone) and its cosine
uniform vec3 u_lightAttenuation[LIGHT_COUNT];
uniform vec3 u_lightSpotDirection[LIGHT_COUNT];
uniform float u_lightSpotExponent[LIGHT_COUNT];
uniform float u_lightSpotCutoff[LIGHT_COUNT];
uniform float u_lightSpotCosCutoff[LIGHT_COUNT];
#endif

// v / |v|, or zero when v is zero; scaled by its largest component first so that neither
// tiny (denormal) nor huge vectors lose their direction in dot(v, v)
vec3 safeNormalize(vec3 v)
{
    float m = max(max(abs(v.x), abs(v.y)), abs(v.z));
    if (!(m > 0.0) || isinf(m))
        return vec3(0.0);
    v /= m;
    return v * inversesqrt(dot(v, v));
}

// x^shininess for x in [0, 1], with 0^0 = 1
float specularPower(float x, float shininess)
{
    return shininess == 0.0 ? 1.0 : pow(x, shininess);
}

// the ambient reflectance: the material's, or the vertex colour (C6)
vec3 ambientReflectance(vec3 color)
{
#if defined(USE_VERTEX_COLOR)
    return color;
#else
    return u_matAmbientReflectance;
#endif
}

// the diffuse reflectance: the material's, or the vertex colour (C6)
vec3 diffuseReflectance(vec3 color)
{
#if defined(USE_VERTEX_COLOR)
    return color;
#else
    return u_matDiffuseReflectance;
#endif
}

// returns intensity of reflected ambient lighting of light i
vec3 ambientLighting(int i, vec3 color)
{
    return ambientReflectance(color) * u_lightAmbientIntensity[i];
}

// returns intensity of diffuse reflection of light i
vec3 diffuseLighting(int i, vec3 N, vec3 L, vec3 color)
{
    float diffuseTerm = clamp(dot(N, L), 0.0, 1.0);
    return diffuseReflectance(color) * u_lightDiffuseIntensity[i] * diffuseTerm;
}

// returns intensity of specular reflection of light i; only where N . L > 0
vec3 specularLighting(int i, vec3 N, vec3 L, vec3 V)
{
    if (!(dot(N, L) > 0.0))
        return vec3(0.0);
#if defined(REFLECTION_BLINN_PHONG)
    vec3 H = safeNormalize(L + V);
    float specularTerm = specularPower(clamp(dot(N, H), 0.0, 1.0), u_matShininess);
#else
    vec3 R = reflect(-L, N);
    float specularTerm = specularPower(clamp(dot(V, R), 0.0, 1.0), u_matShininess);
#endif
    return u_matSpecularReflectance * u_lightSpecularIntensity[i] * specularTerm;
}

// direction from a world-space point to light i, normalized
vec3 directionToLight(int i, vec3 worldPosition)
{
    vec4 p = u_lightPosition[i];
#if defined(LIGHTS_DIRECTIONAL)
    // every light is directional (w = 0): the same vector at every point
    return safeNormalize(p.xyz);
#else
    return safeNormalize(p.w == 0.0 ? p.xyz : p.xyz - worldPosition);
#endif
}

#if defined(LIGHT_FALLOFF)
// C9: light i's spot factor times its distance attenuation at worldPosition, for the unit
// vector L to the light
float falloff(int i, vec3 worldPosition, vec3 L)
{
    float f = 1.0;
    if (u_lightSpotCutoff[i] != 180.0)
    {
        float spot = dot(-L, u_lightSpotDirection[i]);
        f = u_lightSpotCosCutoff[i] < spot ? pow(spot, u_lightSpotExponent[i]) : 0.0;
    }
    vec4 p = u_lightPosition[i];
    if (p.w != 0.0)
    {
        float d = length(p.xyz - worldPosition);
        f /= dot(vec3(1.0, d, d * d), u_lightAttenuation[i]);
    }
    return f;
}
#endif

// the lighting of one point, split into the part the texture modulates (ambient +
// diffuse) and the part added on top (specular); `faceNormal` is the normal of the
// triangle's plane, either way round, or zero where the stage does not know it (C8);
// `color` is the vertex colour (C6)
void lightingAt(vec3 worldPosition, vec3 normal, vec3 faceNormal, vec3 color,
                out vec3 ambientDiffuse, out vec3 specular)
{
#if defined(UNLIT)
    // C7: no normal to light with
    ambientDiffuse = diffuseReflectance(color);
    specular = vec3(0.0);
#else
    vec3 N = safeNormalize(normal);
    vec3 V = safeNormalize(u_cameraPosition - worldPosition);
#if defined(TWO_SIDED)
    // C8: an open surface (a bed, a cloth, a leaf) is seen from both sides: lit on the
    // side of its triangle the camera sees (G, turned toward the eye)
    vec3 G = faceNormal == vec3(0.0) ? N : faceNormal;
    if (dot(G, V) < 0.0)
        G = -G;
    if (dot(N, G) < 0.0)
        N = -N;
#endif
    ambientDiffuse = vec3(0.0);
    specular = vec3(0.0);
    for (int i = 0; i < LIGHT_COUNT; ++i)
    {
        vec3 L = directionToLight(i, worldPosition);
#if defined(LIGHT_FALLOFF)
        float f = falloff(i, worldPosition, L);
        ambientDiffuse += f * (ambientLighting(i, color) + diffuseLighting(i, N, L, color));
#if !defined(NO_SPECULAR)
        specular += f * specularLighting(i, N, L, V);
#endif
#else
        ambientDiffuse += ambientLighting(i, color) + diffuseLighting(i, N, L, color);
#if !defined(NO_SPECULAR)
        specular += specularLighting(i, N, L, V);
#endif
#endif
    }
#endif
}
