"""The data model: tables, includes spliced (the loader), the document JSON form."""
