# resources: desktop integration (installed), icons.
