"""The results store's errors: each message says why a database cannot be used as asked."""


class StoreError(Exception):
    """A results database cannot be used as asked (the message says why and what to do)."""


class StoreExistsError(StoreError):
    """The database already holds a run and resume was not requested."""


class ConfigMismatchError(StoreError):
    """Resume was requested with a config different from the stored one."""


class StoreLockedError(StoreError):
    """Another process's run is writing the database (store/run_lock.py)."""


class SchemaError(StoreError):
    """The file is not a ppdw results database of this schema version."""
