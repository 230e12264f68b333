"""What the simulated controller reports: SIP fields, sonar, ENCODERpac, IOpac, GYROpac.

A mixin of :class:`p2cfg.sim.robot.SimRobot`, apart so the robot module holds the
protocol and the motion, and this one the sensors and the health faults
(:mod:`p2cfg.sim.health`) that change them.

* IOpac (0xF0), in the P3 manual's layout: nDigIn (4), DIGIN, FRONTBUMPS,
  REARBUMPS, IRS, nDigOut (1), DIGOUT, nAn, then nAn u16 analog values.  The
  bumper bytes are the raw inputs, idle high and low when triggered, at the bit
  positions the SIP uses (bits 1-7; bit 0 reads 1), not changed by InvertBumps.
  FRONTBUMPS goes with the SIP's high bumper set (bits 9-15), as ARIA reads it.
* GYROpac (0x98), for a client-side gyro (GyroType 1) after GYRO 1 (ARIA
  ``ArAnalogGyro``): u8 count, then per reading s16 rate (raw, 512 at rest) and
  u8 temperature; four readings (25 ms apart) after every SIP until GYRO 0.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from p2cfg.sim.health import (
    BUMPER_BITS,
    ESTOP_BUTTON,
    FAULT_GYRO,
    FAULT_HOT,
    FAULT_LOW_BATTERY,
    FLAGS_HOT,
    NO_TEMPERATURE,
    SONAR_MAX,
    Health,
    healthy_range,
)

if TYPE_CHECKING:
    from p2cfg.sim.kinematics import Drive
    from p2cfg.sim.models import ModelSpec, Value

#: sonar readings per SIP (the array is reported round-robin)
SONAR_PER_SIP = 16
#: SIP FLAGS bit set by E_STOP until the next motion command
ESTOP_FLAG = 0x20
#: FAULTFLAGS bit 4: the gyro is off (or faulty)
GYRO_OFF_FLAG = FAULT_GYRO
#: analog channels in the IOpac (nothing attached)
IO_ANALOG: tuple[int, ...] = (0, 0, 0, 0)
#: IOpac raw IR byte: no IR sensor triggered (idle high)
IO_IRS_IDLE = 0xFF
#: GYROpac: readings per SIP cycle, the raw rate at rest, raw units per deg/s
GYRO_READINGS = 4
GYRO_REST = 512
GYRO_PER_DEG_S = 1023 / 5.0 * 2.5 / 300


class Sensors:
    """The sensor read-outs of a SimRobot (which sets the attributes below)."""

    health: Health
    spec: ModelSpec
    drive: Drive
    working: dict[str, Value]
    motors_enabled: bool
    sonar_flags: int
    estop: bool
    stall_bumpers: int
    digout: int
    gyro_on: bool
    _sonar_next: int
    _sonar_reads: dict[int, int]

    if TYPE_CHECKING:
        @property
        def firmware_gyro(self) -> bool: ...

    def sip_fields(self) -> dict[str, int]:
        drive, health = self.drive, self.health
        x, y, th = drive.sip_pose()
        left, right = drive.wheel_velocities()
        battery, battery_x10 = health.battery_fields(self.spec.subclass)
        flags = (1 if self.motors_enabled else 0) | self.sonar_flags
        if self.estop:
            flags |= ESTOP_FLAG
        if health.estop:
            flags |= ESTOP_BUTTON
        faults = health.faultflags
        if (self.firmware_gyro and not self.gyro_on) or health.gyro_fault:
            faults |= GYRO_OFF_FLAG
        shutdown = int(self.working.get("ShutdownVoltage", 0) or 0)
        if health.battery is not None and battery < shutdown:
            faults |= FAULT_LOW_BATTERY
        temperature = NO_TEMPERATURE if health.temperature is None else health.temperature
        if health.temperature is not None and temperature > int(
                self.working.get("HighTemperatureShutdown", 127) or 127):
            flags |= FLAGS_HOT
            faults |= FAULT_HOT
        return {
            "stall_bumpers": self.stall_bumper_bits(),
            "fault_flags": faults,
            "x": x, "y": y, "th": th,
            "battery": battery, "flags": flags,
            "left_vel": left, "right_vel": right,
            "digin": 0xFF, "digout": self.digout, "battery_x10": battery_x10,
            "rot_vel": round(drive.w * 10), "temperature": temperature,
        }

    def triggered_bumpers(self) -> int:
        """The bumper segments really pressed (SIP bit positions), whatever InvertBumps says."""
        health = self.health
        invert = BUMPER_BITS if health.invert_bumps else 0
        held = 0 if health.bumpers is None else health.bumpers ^ invert
        return (held | self.stall_bumpers) & BUMPER_BITS

    def stall_bumper_bits(self) -> int:
        """STALL AND BUMPERS as sent: stalls, and the bumper bits after InvertBumps."""
        invert = BUMPER_BITS if self.health.invert_bumps else 0
        stalls = (self.stall_bumpers & ~BUMPER_BITS) | self.health.stall
        return stalls | (self.triggered_bumpers() ^ invert)

    def encoder_bytes(self) -> bytes:
        """The data of an ENCODERpac now: int32 left, int32 right ticks, LE (a dead wheel's 0)."""
        left, right = self.drive.encoders()
        dead = self.health.encoder_dead
        left, right = (0 if "left" in dead else left), (0 if "right" in dead else right)
        return left.to_bytes(4, "little", signed=True) + right.to_bytes(4, "little", signed=True)

    def io_bytes(self) -> bytes:
        """The data of an IOpac now, in the manual's layout (see the module docstring)."""
        raw = ~self.triggered_bumpers() & 0xFFFF  # idle high, low when triggered
        fields = self.sip_fields()
        out = bytearray((4, fields["digin"], raw >> 8, raw & 0xFF, IO_IRS_IDLE,
                         1, fields["digout"], len(IO_ANALOG)))
        for value in IO_ANALOG:
            out += value.to_bytes(2, "little")
        return bytes(out)

    def gyro_bytes(self) -> bytes:
        """The data of a GYROpac: four readings of the raw rate and the temperature."""
        rate = GYRO_REST - round(self.drive.w * GYRO_PER_DEG_S)  # ARIA negates the rate
        temp = self.health.temperature
        temp_byte = 25 if temp is None else max(0, temp)
        out = bytearray((GYRO_READINGS,))
        for _ in range(GYRO_READINGS):
            out += rate.to_bytes(2, "little", signed=True) + bytes((temp_byte,))
        return bytes(out)

    def _sonar(self) -> list[tuple[int, int]]:
        n = self.spec.sonar_num
        if not n or not self.sonar_flags:
            return []
        count = min(n, SONAR_PER_SIP)
        start = self._sonar_next
        self._sonar_next = (start + count) % n
        health = self.health
        out = []
        for i in range(count):
            disc = (start + i) % n
            if disc in health.sonar_dead:
                continue
            reading = self._sonar_reads.get(disc, 0)
            self._sonar_reads[disc] = reading + 1
            if health.open_space:
                rng = SONAR_MAX
            else:
                rng = healthy_range(disc, 0 if disc == health.sonar_stuck else reading)
            out.append((disc, rng))
        return out
