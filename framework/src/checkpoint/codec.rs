//! The checkpoint's byte layout: little-endian numbers, lengths before sequences. A
//! reader that runs out of bytes says so (a truncated checkpoint).

use crate::Vec2;

/// Appends values to a byte buffer.
#[derive(Default)]
pub struct Encoder {
    pub bytes: Vec<u8>,
}

impl Encoder {
    pub fn u64(&mut self, x: u64) {
        self.bytes.extend_from_slice(&x.to_le_bytes());
    }
    pub fn f64(&mut self, x: f64) {
        self.u64(x.to_bits());
    }
    pub fn bool(&mut self, x: bool) {
        self.bytes.push(x as u8);
    }
    pub fn f64s(&mut self, xs: &[f64]) {
        self.u64(xs.len() as u64);
        xs.iter().for_each(|&x| self.f64(x));
    }
    pub fn f32s(&mut self, xs: &[f32]) {
        self.u64(xs.len() as u64);
        xs.iter()
            .for_each(|&x| self.bytes.extend_from_slice(&x.to_bits().to_le_bytes()));
    }
    pub fn vec2s(&mut self, xs: &[Vec2]) {
        self.u64(xs.len() as u64);
        xs.iter().for_each(|x| {
            self.f64(x.x);
            self.f64(x.y)
        });
    }
    pub fn bools(&mut self, xs: &[bool]) {
        self.u64(xs.len() as u64);
        xs.iter().for_each(|&x| self.bool(x));
    }
    pub fn blob(&mut self, bytes: &[u8]) {
        self.u64(bytes.len() as u64);
        self.bytes.extend_from_slice(bytes);
    }
    pub fn text(&mut self, s: &str) {
        self.blob(s.as_bytes());
    }
}

/// Reads values back in the order they were encoded.
pub struct Decoder<'a> {
    bytes: &'a [u8],
    at: usize,
}

/// What a decoder reports: the checkpoint ends early or holds what it cannot.
pub type Decoded<T> = Result<T, String>;

impl<'a> Decoder<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Decoder { bytes, at: 0 }
    }
    fn take(&mut self, n: usize) -> Decoded<&'a [u8]> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let end = end.ok_or_else(|| "it ends early (truncated)".to_owned())?;
        let slice = &self.bytes[self.at..end];
        self.at = end;
        Ok(slice)
    }
    pub fn u64(&mut self) -> Decoded<u64> {
        Ok(u64::from_le_bytes(
            self.take(8)?.try_into().expect("8 bytes"),
        ))
    }
    pub fn f64(&mut self) -> Decoded<f64> {
        self.u64().map(f64::from_bits)
    }
    pub fn bool(&mut self) -> Decoded<bool> {
        Ok(self.take(1)?[0] != 0)
    }
    /// A length, at most what the remaining bytes can hold at `size` bytes each.
    fn len(&mut self, size: usize) -> Decoded<usize> {
        let n = self.u64()?;
        match usize::try_from(n) {
            Ok(n) if n.saturating_mul(size) <= self.bytes.len() - self.at => Ok(n),
            _ => Err("it ends early (truncated)".into()),
        }
    }
    pub fn f64s(&mut self) -> Decoded<Vec<f64>> {
        let n = self.len(8)?;
        (0..n).map(|_| self.f64()).collect()
    }
    pub fn f32s(&mut self) -> Decoded<Vec<f32>> {
        let n = self.len(4)?;
        (0..n)
            .map(|_| {
                let bytes = self.take(4)?.try_into().expect("4 bytes");
                Ok(f32::from_bits(u32::from_le_bytes(bytes)))
            })
            .collect()
    }
    pub fn vec2s(&mut self) -> Decoded<Vec<Vec2>> {
        let n = self.len(16)?;
        (0..n)
            .map(|_| Ok(Vec2::new(self.f64()?, self.f64()?)))
            .collect()
    }
    pub fn bools(&mut self) -> Decoded<Vec<bool>> {
        let n = self.len(1)?;
        (0..n).map(|_| self.bool()).collect()
    }
    pub fn blob(&mut self) -> Decoded<&'a [u8]> {
        let n = self.len(1)?;
        self.take(n)
    }
    pub fn text(&mut self) -> Decoded<String> {
        String::from_utf8(self.blob()?.to_vec()).map_err(|_| "a name is not UTF-8".into())
    }
    /// Every byte was read.
    pub fn finish(&self) -> Decoded<()> {
        match self.at == self.bytes.len() {
            true => Ok(()),
            false => Err("it holds more than this version writes".into()),
        }
    }
}
