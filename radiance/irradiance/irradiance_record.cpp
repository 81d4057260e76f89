#include "radiance/irradiance/irradiance_record.h"

#include "core/util/binary_io.h"

namespace trc {

void IrradianceRecord::write(BinaryWriter &w) const {
    RecordSupport::write(w);
    w.putFixed(E);
    w.putFixed(rotationalGradient);
    w.putFixed(translationalGradient);
}

IrradianceRecord IrradianceRecord::read(BinaryReader &in) {
    IrradianceRecord r;
    static_cast<RecordSupport &>(r) = RecordSupport::read(in);
    in.getFixed(r.E);
    in.getFixed(r.rotationalGradient);
    in.getFixed(r.translationalGradient);
    return r;
}

bool finiteValue(const IrradianceRecord &r) { return isFinite(r.E) && r.rotationalGradient.allFinite() && r.translationalGradient.allFinite(); }

} // namespace trc
