// Helpers shared by the FMI 2.0 and FMI 3.0 call-sequence fuzz targets (included by both bodies):
// the fuzzer's bytes as call arguments, and a model's Real value references.

#[allow(dead_code)]
struct Bytes<'a>(&'a [u8]);

#[allow(dead_code)]
impl Bytes<'_> {
    fn u8(&mut self) -> u8 {
        let (h, t) = self.0.split_first().map(|(h, t)| (*h, t)).unwrap_or((0, &[]));
        self.0 = t;
        h
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    fn bool(&mut self) -> bool {
        self.u8() % 2 == 0
    }
    fn f64(&mut self) -> f64 {
        match self.u8() % 8 {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => -1.0,
            3 => 0.0,
            4 => f64::from(self.u8()) * 1e-3,
            _ => f64::from_le_bytes(std::array::from_fn(|_| self.u8())),
        }
    }
    fn vr(&mut self) -> u32 {
        if self.u8() % 16 == 0 { self.u32() } else { u32::from(self.u8()) }
    }
    fn empty(&self) -> bool {
        self.0.is_empty()
    }
}

/// The value references of the Real variables of a model's table.
pub fn real_vrs<V: fmi2::Variables>() -> Vec<u32> {
    V::ALL
        .iter()
        .filter(|v| matches!(v.def().start, fmi2::Start::Real(_)))
        .map(|v| v.vr())
        .collect()
}
