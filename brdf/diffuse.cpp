#include "brdf/diffuse.h"

#include "core/util/sampling.h"

namespace trc {

Color3f Diffuse::doEval(const Vector3f &wi, const Vector3f &wo, BsdfLobe lobes) const {
    if (!reflects(wi, wo, lobes)) return Color3f::Zero();
    return albedo_ * kInvPi;
}

BsdfSample Diffuse::doSample(const Vector3f &wo, const Point2f &u, float, BsdfLobe lobes) const {
    if (!hasLobe(lobes, BsdfLobe::Diffuse)) return BsdfSample();
    return finishSample(*this, squareToCosineHemisphere(u), wo, lobes);
}

float Diffuse::doPdf(const Vector3f &wi, const Vector3f &wo, BsdfLobe lobes) const {
    return reflects(wi, wo, lobes) ? squareToCosineHemispherePdf(wi) : 0.0f;
}

Color3f Diffuse::doEvalPdf(const Vector3f &wi, const Vector3f &wo, float &pdfOut, BsdfLobe lobes) const {
    pdfOut = doPdf(wi, wo, lobes);
    return doEval(wi, wo, lobes);
}

} // namespace trc
