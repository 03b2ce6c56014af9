import { Color, ShaderMaterial, Vector3, type ColorRepresentation } from 'three';

/**
 * The attitude scene's lights, in world coordinates: a hemisphere (sky from +Y, ground below)
 * and one sun aimed at the origin. As three.js lights they would be
 * HemisphereLight(sky, ground, hemiIntensity) and DirectionalLight(sun, sunIntensity) at sunPosition.
 */
export const SCENE_LIGHTS = {
  sky: 0xffffff,
  ground: 0x9aa3ad,
  hemiIntensity: 2.0,
  sun: 0xffffff,
  sunIntensity: 2.0,
  sunPosition: [1.2, 2.4, 1.8],
} as const;

// linear colours times intensity, and unit directions: what three.js hands its shaders
const SKY = new Color(SCENE_LIGHTS.sky).multiplyScalar(SCENE_LIGHTS.hemiIntensity);
const GROUND = new Color(SCENE_LIGHTS.ground).multiplyScalar(SCENE_LIGHTS.hemiIntensity);
const UP = new Vector3(0, 1, 0);
const SUN = new Color(SCENE_LIGHTS.sun).multiplyScalar(SCENE_LIGHTS.sunIntensity);
const SUN_DIRECTION = new Vector3(...SCENE_LIGHTS.sunPosition).normalize();

// The same light for every material: one set of uniform objects, shared.
const LIGHTS = {
  skyColor: { value: SKY },
  groundColor: { value: GROUND },
  hemiDirection: { value: UP },
  sunColor: { value: SUN },
  sunDirection: { value: SUN_DIRECTION },
};

const VERTEX = /* glsl */ `
varying vec3 vNormal;
varying vec3 vViewPosition;
void main() {
  vNormal = normalize( normalMatrix * normal );
  vec4 mvPosition = modelViewMatrix * vec4( position, 1.0 );
  vViewPosition = - mvPosition.xyz;
  gl_Position = projectionMatrix * mvPosition;
}`;

// MeshStandardMaterial's model (three r187) for what this scene has: no maps, no environment,
// one hemisphere light and one directional light, IOR 1.5 (F0 0.04), lit in view space.
const FRAGMENT = /* glsl */ `
#define RECIPROCAL_PI 0.3183098861837907
uniform vec3 diffuse;
uniform float opacity;
uniform float roughness;
uniform float metalness;
uniform sampler2D dfgLUT;
uniform vec3 skyColor;
uniform vec3 groundColor;
uniform vec3 hemiDirection;
uniform vec3 sunColor;
uniform vec3 sunDirection;
varying vec3 vNormal;
varying vec3 vViewPosition;

vec3 fresnelSchlick( vec3 f0, float dotVH ) {
  float fresnel = exp2( ( - 5.55473 * dotVH - 6.98316 ) * dotVH );
  return f0 * ( 1.0 - fresnel ) + fresnel;
}

void main() {
  vec3 n = normalize( vNormal );
  vec3 v = normalize( vViewPosition );
  // a curved surface's normal changes across a pixel: three widens the highlight by as much
  vec3 dxy = max( abs( dFdx( n ) ), abs( dFdy( n ) ) );
  float rough = min( max( roughness, 0.045 ) + max( max( dxy.x, dxy.y ), dxy.z ), 1.0 );
  vec3 albedo = diffuse * ( 1.0 - metalness );
  vec3 f0 = mix( vec3( 0.04 ), diffuse, metalness );
  float dotNV = clamp( dot( n, v ), 0.0, 1.0 );
  vec2 dfg = texture2D( dfgLUT, vec2( rough, dotNV ) ).rg;

  // the sun: GGX specular with multiple-scattering compensation, Lambert diffuse under the Fresnel
  vec3 l = normalize( mat3( viewMatrix ) * sunDirection );
  vec3 h = normalize( l + v );
  float dotNL = clamp( dot( n, l ), 0.0, 1.0 );
  float dotNH = clamp( dot( n, h ), 0.0, 1.0 );
  float dotVH = clamp( dot( v, h ), 0.0, 1.0 );
  float a2 = rough * rough * rough * rough;
  float gv = dotNL * sqrt( a2 + ( 1.0 - a2 ) * dotNV * dotNV );
  float gl = dotNV * sqrt( a2 + ( 1.0 - a2 ) * dotNL * dotNL );
  float visibility = 0.5 / max( gv + gl, 1e-6 );
  float denom = dotNH * dotNH * ( a2 - 1.0 ) + 1.0;
  float distribution = RECIPROCAL_PI * a2 / ( denom * denom );
  vec3 compensation = 1.0 + f0 * ( 1.0 / ( dfg.x + dfg.y ) - 1.0 );
  vec3 irradiance = dotNL * sunColor;
  vec3 light = irradiance * fresnelSchlick( f0, dotVH ) * ( visibility * distribution ) * compensation;
  light += irradiance * RECIPROCAL_PI * albedo * ( 1.0 - fresnelSchlick( vec3( 0.04 ), dotVH ) );

  // the hemisphere: diffuse only, less what the specular lobe takes (single and multiple scattering)
  float weight = 0.5 * dot( n, normalize( mat3( viewMatrix ) * hemiDirection ) ) + 0.5;
  vec3 hemi = mix( groundColor, skyColor, weight );
  float fssEss = 0.04 * dfg.x + dfg.y;
  float ems = 1.0 - ( dfg.x + dfg.y );
  float favg = 0.04 + 0.96 * 0.047619;
  float fms = fssEss * favg / ( 1.0 - ems * favg );
  light += hemi * RECIPROCAL_PI * albedo * ( 1.0 - fssEss - fms * ems );

  gl_FragColor = linearToOutputTexel( vec4( light, opacity ) );
}`;

export interface LitMaterialSettings {
  color: ColorRepresentation;
  /** 0 (mirror) to 1 (matte), as MeshStandardMaterial's. */
  roughness: number;
  /** 0 (dielectric) to 1 (metal); default 0. */
  metalness?: number;
  /** Below 1: see-through (blended, no depth write). Default 1. */
  opacity?: number;
}

/**
 * A solid, untextured surface lit as MeshStandardMaterial lights it under the attitude scene's
 * hemisphere and sun, for what the first frame draws: the same look from a much smaller shader,
 * which a software GL (SwiftShader) compiles in a fraction of the time. The lights are part of
 * the material, so the scene holds no light objects.
 */
export class LitMaterial extends ShaderMaterial {
  constructor(s: LitMaterialSettings) {
    const opacity = s.opacity ?? 1;
    super({
      vertexShader: VERTEX,
      fragmentShader: FRAGMENT,
      uniforms: {
        diffuse: { value: new Color(s.color) },
        opacity: { value: opacity },
        roughness: { value: s.roughness },
        metalness: { value: s.metalness ?? 0 },
        // the renderer fills any material's dfgLUT with three's DFG table (what MeshStandardMaterial samples)
        dfgLUT: { value: null },
        ...LIGHTS,
      },
      transparent: opacity < 1,
      depthWrite: opacity >= 1,
    });
  }
}
