// The host functions shader.h declares [unsupported]: photons and photon storage, irradiance
// and final gathering, the mi_call_photon(vol)_material variants, scatter-type choice, phenomenon cloning and cache
// flushing, and a few database and geometry queries. They exist so that shader libraries
// referencing them load. Each call reports the function once
// per process (mirage::report_unsupported deduplicates) and returns the "nothing" answer:
// miFALSE, 0, NULL or miNULLTAG; colour results become black (0, 0, 0, 0) and other outputs
// whose size is known are zeroed. Inputs (photon energies, directions, values to store) are
// left alone.
#include <cstring>

#include "engine/host/host_log.h"
#include "shader.h"

namespace {

void set_black(miColor* c) {
    if (c) *c = miColor{0.0f, 0.0f, 0.0f, 0.0f};
}
template <typename T>
void set_zero(T* p) {
    if (p) *p = T{};
}

// The common body: report, black result, miFALSE.
miBoolean unsupported_color(const char* name, miColor* result) {
    mirage::report_unsupported(name);
    set_black(result);
    return miFALSE;
}

}  // namespace

extern "C" {

// ---- 8.2 Tracing ---------------------------------------------------------------------------

miBoolean mi_call_photon_material(miColor* result, miState*) {
    return unsupported_color("mi_call_photon_material", result);
}
miBoolean mi_call_photonvol_material(miColor* result, miState*) {
    return unsupported_color("mi_call_photonvol_material", result);
}
miBoolean mi_ray_falloff(const miState*, double* start, double* stop) {
    mirage::report_unsupported("mi_ray_falloff");
    set_zero(start);
    set_zero(stop);
    return miFALSE;
}
miBoolean mi_ray_offset(const miState*, double* offset) {
    mirage::report_unsupported("mi_ray_offset");
    set_zero(offset);
    return miFALSE;
}

// ---- 8.9 Scatter type ----------------------------------------------------------------------

// miRAY_NONE: "no scattering chosen" [assumed; mental ray would return a miPHOTON_* type].
miRay_type mi_choose_scatter_type(miState*, miScalar, miColor*, miColor*, miColor*) {
    mirage::report_unsupported("mi_choose_scatter_type");
    return miRAY_NONE;
}

// ---- 8.14 Database -------------------------------------------------------------------------

void* mi_db_access_type(int* type, miTag) {
    mirage::report_unsupported("mi_db_access_type");
    set_zero(type);
    return nullptr;
}
int mi_db_type(miTag) {
    mirage::report_unsupported("mi_db_type");
    return 0;
}
int mi_db_size(miTag) {
    mirage::report_unsupported("mi_db_size");
    return 0;
}
void** mi_shader_info(miState*) {
    mirage::report_unsupported("mi_shader_info");
    return nullptr;
}

// ---- 8.16 Phenomena ------------------------------------------------------------------------

miTag mi_phen_clone(miState*, miTag) {
    mirage::report_unsupported("mi_phen_clone");
    return miNULLTAG;
}
void mi_phen_unclone(miTag) { mirage::report_unsupported("mi_phen_unclone"); }
void mi_flush_cache(miState*) { mirage::report_unsupported("mi_flush_cache"); }

// ---- 8.17 Global illumination and photons --------------------------------------------------

miBoolean mi_compute_irradiance(miColor* result, miState*) {
    return unsupported_color("mi_compute_irradiance", result);
}
miBoolean mi_compute_irradiance_backside(miColor* result, miState*) {
    return unsupported_color("mi_compute_irradiance_backside", result);
}
miBoolean mi_compute_directional_irradiance(miColor* result, miState*, miScalar, miScalar,
                                            miScalar) {
    return unsupported_color("mi_compute_directional_irradiance", result);
}
miBoolean mi_compute_volume_irradiance(miColor* result, miState*) {
    return unsupported_color("mi_compute_volume_irradiance", result);
}
miBoolean mi_compute_avg_radiance(miColor* result, miState*, miUchar, struct miIrrad_options*) {
    return unsupported_color("mi_compute_avg_radiance", result);
}
miBoolean mi_finalgather_store(miColor* result, miState*, int) {
    return unsupported_color("mi_finalgather_store", result);
}
miBoolean mi_store_photon(miColor*, miState*) {
    mirage::report_unsupported("mi_store_photon");
    return miFALSE;
}
miBoolean mi_store_volume_photon(miColor*, miState*) {
    mirage::report_unsupported("mi_store_volume_photon");
    return miFALSE;
}
miBoolean mi_photon_reflection_specular(miColor*, miState*, miVector*) {
    mirage::report_unsupported("mi_photon_reflection_specular");
    return miFALSE;
}
miBoolean mi_photon_reflection_glossy(miColor*, miState*, miVector*) {
    mirage::report_unsupported("mi_photon_reflection_glossy");
    return miFALSE;
}
miBoolean mi_photon_reflection_diffuse(miColor*, miState*, miVector*) {
    mirage::report_unsupported("mi_photon_reflection_diffuse");
    return miFALSE;
}
miBoolean mi_photon_transmission_specular(miColor*, miState*, miVector*) {
    mirage::report_unsupported("mi_photon_transmission_specular");
    return miFALSE;
}
miBoolean mi_photon_transmission_glossy(miColor*, miState*, miVector*) {
    mirage::report_unsupported("mi_photon_transmission_glossy");
    return miFALSE;
}
miBoolean mi_photon_transmission_diffuse(miColor*, miState*, miVector*) {
    mirage::report_unsupported("mi_photon_transmission_diffuse");
    return miFALSE;
}
miBoolean mi_photon_volume_scattering(miColor*, miState*, miVector*) {
    mirage::report_unsupported("mi_photon_volume_scattering");
    return miFALSE;
}
miBoolean mi_photon_transparent(miColor*, miState*) {
    mirage::report_unsupported("mi_photon_transparent");
    return miFALSE;
}

}  // extern "C"
