//! Heap accounting for `sph bench`'s memory per particle: the bytes a vector
//! holds (its capacity, not its length), summed over a solver structure.

/// Bytes of heap held by a vector [B].
#[inline]
pub fn vec_bytes<T>(v: &Vec<T>) -> usize {
    v.capacity() * std::mem::size_of::<T>()
}

/// Structures that can report the heap they hold [B].
pub trait HeapBytes {
    fn heap_bytes(&self) -> usize;
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn counts_capacity() {
        let v: Vec<f64> = Vec::with_capacity(10);
        assert_eq!(vec_bytes(&v), 80);
    }
}
