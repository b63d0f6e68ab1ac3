//! What an exported policy needs on a microcontroller, and whether that fits the board the
//! seeds' robots carry, an Arduino Mega 2560 (256 KB flash, 8 KB RAM).

/// The Mega 2560's flash, bytes.
pub const MEGA_FLASH: usize = 256 * 1024;
/// The Mega 2560's RAM, bytes.
pub const MEGA_RAM: usize = 8 * 1024;
/// Flash kept for the bootloader (8 KB) and the sketch's own code, including the forward pass
/// and the serial and servo libraries (8 KB more).
pub const FLASH_RESERVE: usize = 16 * 1024;
/// RAM kept for the stack, the Arduino core and the sketch's own variables.
pub const RAM_RESERVE: usize = 4 * 1024;
/// AVR's near program-memory reads (`pgm_read_float`) reach the first 64 KB of flash only.
pub const NEAR_FLASH: usize = 64 * 1024;

/// A policy's memory need.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Footprint {
    /// Constant data (weights, tables, bounds) in flash, bytes.
    pub flash: usize,
    /// Scratch the forward pass keeps in RAM, bytes.
    pub ram: usize,
}

impl Footprint {
    /// Whether it fits a Mega 2560, in words for the header.
    pub fn mega_verdict(&self) -> String {
        let (flash, ram) = (MEGA_FLASH - FLASH_RESERVE, MEGA_RAM - RAM_RESERVE);
        let room = format!(
            "(needs {} B flash of {flash} B left after {FLASH_RESERVE} B for bootloader and code, \
             {} B RAM of {ram} B left after {RAM_RESERVE} B for stack and sketch)",
            self.flash, self.ram
        );
        if self.ram > ram {
            format!("does not fit: too little RAM {room}")
        } else if self.flash > flash {
            format!("does not fit: too little flash {room}")
        } else if self.flash > NEAR_FLASH - FLASH_RESERVE {
            format!("fits, but past 48 KB of data the AVR reads need pgm_read_*_far {room}")
        } else {
            format!("fits {room}")
        }
    }
}
