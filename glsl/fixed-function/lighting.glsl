// The fixed-function pipeline's lighting (OpenGL 2.1 specification, section 2.14.1), in
// eye space, written after Mesa's fixed-function vertex program (src/mesa/main/
// ffvertex_prog.c), which the legacy backend runs. The loader puts this file after
// `#version` and the variant's #defines (LIGHT_COUNT, SHADING_*, USE_TEXTURE,
// USE_VERTEX_COLOR, and the state the scene enables: USE_SPOT, USE_ATTENUATION,
// LOCAL_VIEWER, TWO_SIDED, SEPARATE_SPECULAR, NORMALIZE, RESCALE_NORMAL).
// As Mesa generates its program for the enabled state only, a variant holds the code of
// what its scene uses: without USE_SPOT every light's cutoff is 180 (no cone), without
// USE_ATTENUATION every positional light's attenuation is (1, 0, 0), and the code each
// of them skips would multiply by 1.
// src/reference/ mirrors these functions name by name, in this order.
//
//     c = e_cm + a_cm * a_cs
//         + sum_i att_i * spot_i * [ a_cm * a_cli + (N . VP_i) d_cm * d_cli
//                                    + f_i * (N . H_i)^s_rm * s_cm * s_cli ]
//
// Where the specification leaves room, this does what Mesa does (LEGACY.md lists it):
//  F1  Normalization is v * inversesqrt(v . v), as Mesa's rsq; a zero vector gives NaN,
//      which the per-vertex clamp turns into 0 (black), as on Mesa.
//  F2  The specular term needs N . VP > 0 strictly (f_i); the dot products are clamped
//      at 0 (u (.) v = max(u . v, 0)); the exponent is clamped to [-128, 128] as Mesa's LIT.
//  F3  Shininess 0 gives a specular factor of 1 wherever N . VP > 0 (0^0 = 1), Mesa's
//      "shininess is zero" path, so no driver's pow(0, 0) is involved.
//  F4  The spot test is strict: cos(cutoff) < -VP . s_d; cos(cutoff) is computed as Mesa
//      does (cosf of the cutoff in radians, clamped at 0) and passed in.
//  F5  Attenuation is 1 / (k_c + k_l d + k_q d^2) with d = 1 / inversesqrt(VP . VP), for
//      positional lights only; directional lights are never attenuated.
//  F6  The ambient term of each light is attenuated (and spotted) too, as the equation says.
//  F7  Infinite viewer: H = normalize(VP + (0, 0, 1)); for a directional light H is
//      precomputed on the CPU (u_lightHalfVector), as Mesa's STATE_LIGHT_HALF_VECTOR.
//      Local viewer: H = normalize(VP - normalize(eye position)).
//  F8  Two-sided lighting lights every vertex twice: the front with N and the front
//      material, the back with -N and the back material; the fragment shader picks one by
//      gl_FrontFacing (the fixed-function pipeline picks per primitive by facing).
//  F9  Each colour is clamped to [0, 1] per vertex (GL_CLAMP_VERTEX_COLOR), before
//      interpolation; under GL_SEPARATE_SPECULAR_COLOR the primary (emission + ambient +
//      diffuse) and the secondary (specular) colours are clamped apart.
//  F10 USE_VERTEX_COLOR is GL_COLOR_MATERIAL with glColorMaterial(GL_FRONT_AND_BACK,
//      GL_AMBIENT_AND_DIFFUSE): the vertex colour is both materials' ambient and diffuse
//      reflectance (and u_mat*/u_backMat* Ambient and Diffuse are unused).

// u_lightPosition[i]: eye-space position (w = 1), or unit eye-space direction to the light
// (w = 0); the legacy backend gives glLightfv the world-space value with the view matrix
// loaded, so that OpenGL transforms it into the same eye space
uniform vec4 u_lightPosition[LIGHT_COUNT];
// directional lights under an infinite viewer: normalize(VP + (0, 0, 1))
uniform vec3 u_lightHalfVector[LIGHT_COUNT];
uniform vec3 u_lightAmbientIntensity[LIGHT_COUNT];
uniform vec3 u_lightDiffuseIntensity[LIGHT_COUNT];
uniform vec3 u_lightSpecularIntensity[LIGHT_COUNT];
// k_c, k_l, k_q (USE_ATTENUATION only)
uniform vec3 u_lightAttenuation[LIGHT_COUNT];
// unit eye-space spot direction, exponent, cutoff in degrees (180: no cone), cos(cutoff)
// (USE_SPOT only)
uniform vec3 u_lightSpotDirection[LIGHT_COUNT];
uniform float u_lightSpotExponent[LIGHT_COUNT];
uniform float u_lightSpotCutoff[LIGHT_COUNT];
uniform float u_lightSpotCosCutoff[LIGHT_COUNT];

// the light model (the rest of it is LOCAL_VIEWER, TWO_SIDED and SEPARATE_SPECULAR)
uniform vec3 u_globalAmbient;

// the front material
uniform vec3 u_matEmission;
uniform vec3 u_matAmbientReflectance;
uniform vec3 u_matDiffuseReflectance;
uniform vec3 u_matSpecularReflectance;
uniform float u_matShininess;

// the back material (TWO_SIDED only)
uniform vec3 u_backMatEmission;
uniform vec3 u_backMatAmbientReflectance;
uniform vec3 u_backMatDiffuseReflectance;
uniform vec3 u_backMatSpecularReflectance;
uniform float u_backMatShininess;

// normals: the inverse-transpose of the modelview's upper 3x3, then used as transformed,
// or GL_RESCALE_NORMAL (RESCALE_NORMAL: times u_normalScale), or GL_NORMALIZE (NORMALIZE)
uniform mat3 u_normalMat;
uniform float u_normalScale;

// v / |v| as Mesa computes it: v * rsq(v . v)
vec3 normalizeRsq(vec3 v)
{
    return v * inversesqrt(dot(v, v));
}

// the eye-space normal: n M^-1, then GL_RESCALE_NORMAL or GL_NORMALIZE
vec3 eyeNormal(vec3 normal)
{
    vec3 n = u_normalMat * normal;
#if defined(NORMALIZE)
    return normalizeRsq(n);
#elif defined(RESCALE_NORMAL)
    return n * u_normalScale;
#else
    return n;
#endif
}

// Mesa's LIT: the factors of the ambient, diffuse and specular terms of one light
vec3 lit(float NdotL, float NdotH, float shininess)
{
    float specular = 0.0;
    if (NdotL > 0.0)
        specular = shininess == 0.0 ? 1.0 : pow(max(NdotH, 0.0), clamp(shininess, -128.0, 128.0));
    return vec3(1.0, max(NdotL, 0.0), specular);
}

// att_i * spot_i of light i, for the unit vector VP to the light at 1 / invDistance
float attenuation(int i, vec3 VP, float invDistance)
{
    float att = 1.0;
#if defined(USE_SPOT)
    if (u_lightSpotCutoff[i] != 180.0)
    {
        float spot = dot(-VP, u_lightSpotDirection[i]);
        att = u_lightSpotCosCutoff[i] < spot ? pow(spot, u_lightSpotExponent[i]) : 0.0;
    }
#endif
#if defined(USE_ATTENUATION)
    if (u_lightPosition[i].w != 0.0 && u_lightAttenuation[i] != vec3(1.0, 0.0, 0.0))
    {
        float d = 1.0 / invDistance;
        att = (1.0 / dot(vec3(1.0, d, d * d), u_lightAttenuation[i])) * att;
    }
#endif
    return att;
}

// adds light i's terms to one side's primary and secondary colours
void lightSide(int i, float NdotL, float NdotH, float att, vec3 ambient, vec3 diffuse,
               vec3 specular, float shininess, inout vec3 primary, inout vec3 secondary)
{
    vec3 l = lit(NdotL, NdotH, shininess) * att;
    primary += l.x * (u_lightAmbientIntensity[i] * ambient);
    primary += l.y * (u_lightDiffuseIntensity[i] * diffuse);
    vec3 s = l.z * (u_lightSpecularIntensity[i] * specular);
#if defined(SEPARATE_SPECULAR)
    secondary += s;
#else
    primary += s;
#endif
}

// the lit colours of one vertex at eyePosition with the eye-space normal N and the vertex
// colour (read under USE_VERTEX_COLOR only), clamped: front and back, primary (alpha: the
// diffuse alpha, 1) and secondary (zero unless SEPARATE_SPECULAR); the back colours are
// zero unless TWO_SIDED
void lightVertex(vec3 eyePosition, vec3 N, vec3 color, out vec4 frontPrimary,
                 out vec3 frontSecondary, out vec4 backPrimary, out vec3 backSecondary)
{
#if defined(USE_VERTEX_COLOR)
    vec3 ambient = color, diffuse = color, backAmbient = color, backDiffuse = color;
#else
    vec3 ambient = u_matAmbientReflectance, diffuse = u_matDiffuseReflectance;
    vec3 backAmbient = u_backMatAmbientReflectance, backDiffuse = u_backMatDiffuseReflectance;
#endif
    vec3 front0 = u_matEmission + u_globalAmbient * ambient;
    vec3 front1 = vec3(0.0);
    vec3 back0 = vec3(0.0);
    vec3 back1 = vec3(0.0);
#if defined(TWO_SIDED)
    back0 = u_backMatEmission + u_globalAmbient * backAmbient;
#endif
#if defined(LOCAL_VIEWER)
    vec3 eyeHat = normalizeRsq(eyePosition);
#endif
    for (int i = 0; i < LIGHT_COUNT; ++i)
    {
        vec4 P = u_lightPosition[i];
        vec3 VP = P.xyz;
        float invDistance = 0.0;
        if (P.w != 0.0)
        {
            VP = P.xyz - eyePosition;
            invDistance = inversesqrt(dot(VP, VP));
            VP *= invDistance;
        }
        float att = attenuation(i, VP, invDistance);
#if defined(LOCAL_VIEWER)
        vec3 H = normalizeRsq(VP - eyeHat);
#else
        vec3 H;
        if (P.w == 0.0)
            H = u_lightHalfVector[i];
        else
            H = normalizeRsq(VP + vec3(0.0, 0.0, 1.0));
#endif
        float NdotL = dot(N, VP);
        float NdotH = dot(N, H);
        lightSide(i, NdotL, NdotH, att, ambient, diffuse, u_matSpecularReflectance,
                  u_matShininess, front0, front1);
#if defined(TWO_SIDED)
        lightSide(i, -NdotL, -NdotH, att, backAmbient, backDiffuse,
                  u_backMatSpecularReflectance, u_backMatShininess, back0, back1);
#endif
    }
    frontPrimary = vec4(clamp(front0, 0.0, 1.0), 1.0);
    frontSecondary = clamp(front1, 0.0, 1.0);
    backPrimary = vec4(clamp(back0, 0.0, 1.0), 1.0);
    backSecondary = clamp(back1, 0.0, 1.0);
}
