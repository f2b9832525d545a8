# Log mapping for simulated logs of the Mettler R-50 hover mames with SI units
# in theeal helicopter's sensors measure is read: body velocities,
# rates,d
signals:
?  north: roll and pitch, an       dithe   